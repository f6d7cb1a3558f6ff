"""The navigation suite under each camera profile: success, collisions and clearance per world.

Runs ``taunav suite`` (every bundled navigation world, ``--seeds`` seeds) once per
``--profile`` (``sensor.profile``: ideal, indoor, dim; default all three), as a user would, in a
child process, and prints one JSON object: per profile and world the runs, successes,
collisions, time-outs, blocked runs and the mean minimum clearance, plus per world the relative
drop of the mean minimum clearance from ideal to each other profile (issue #12's acceptance
asks for at most 20 % from ideal to indoor, and 0 collisions under ideal and indoor).

``--from DIR`` summarises suites already run instead (``DIR/<profile>/suite.json``, as this
script writes them with ``--out DIR``). The full tables take 10-20 minutes per profile at the
default 752x480 with ``--jobs 2`` on a quiet 2-core machine; ``--set camera.width_px=376
--set camera.height_px=240`` is about four times faster.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from lib import machine

PROFILES = ("ideal", "indoor", "dim")
#: The taunav command line in a child process of this interpreter.
_CLI = "import sys; from taunav.cli import main; sys.exit(main(sys.argv[1:]))"


def run_suite(profile: str, args: argparse.Namespace) -> Path:
    """``taunav suite`` for one profile into ``args.out / profile``; its suite.json."""
    out = args.out / profile
    command = [sys.executable, "-c", _CLI, "suite", "--seeds", str(args.seeds), "--jobs",
               str(args.jobs), "--out", str(out), "--no-progress",
               "--set", f"sensor.profile={profile}"]  # fmt: skip
    for option in args.set:
        command += ["--set", option]
    if args.worlds:
        command += ["--worlds", *args.worlds]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    return out / "suite.json"


def summarise(suite_json: Path) -> dict[str, dict[str, Any]]:
    """Per world: runs, successes, collisions, time-outs, blocked, mean minimum clearance."""
    runs = json.loads(suite_json.read_text(encoding="utf-8"))["runs"]
    worlds: dict[str, dict[str, Any]] = {}
    for run in runs:
        fresh = {"runs": 0, "success": 0, "collisions": 0, "timeouts": 0, "blocked": 0}
        entry = worlds.setdefault(run["world"], {**fresh, "clear": []})
        entry["runs"] += 1
        entry["success"] += bool(run["success"])
        entry["collisions"] += bool(run["collided"])
        entry["timeouts"] += run["outcome"] == "timeout"
        entry["blocked"] += bool(run["blocked"])
        entry["clear"].append(float(run["min_clearance_m"]))
    for entry in worlds.values():
        entry["mean_min_clearance_m"] = statistics.fmean(entry.pop("clear"))
    return worlds


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", action="append", choices=PROFILES, default=[])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--worlds", nargs="+", default=[])
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--out", type=Path, default=Path("out/profiles"))
    parser.add_argument("--from", dest="source", type=Path, default=None,
                        help="summarise DIR/<profile>/suite.json instead of running")  # fmt: skip
    args = parser.parse_args()
    profiles = args.profile or list(PROFILES)
    started = time.perf_counter()
    tables: dict[str, Any] = {}
    for profile in profiles:
        path = (args.source / profile / "suite.json") if args.source else run_suite(profile, args)
        if not path.exists():
            print(f"profiles: no {path}", file=sys.stderr)
            return 2
        tables[profile] = summarise(path)
    drops: dict[str, dict[str, float | None]] = {}
    if "ideal" in tables:
        for profile in (p for p in profiles if p != "ideal"):
            drops[profile] = {}
            for world, entry in tables[profile].items():
                ideal = tables["ideal"].get(world, {}).get("mean_min_clearance_m")
                drop = None if not ideal else 1.0 - entry["mean_min_clearance_m"] / ideal
                drops[profile][world] = drop
    out = {
        "machine": machine.machine(),
        "seeds": args.seeds,
        "set": args.set,
        "profiles": tables,
        "totals": {
            p: {k: sum(e[k] for e in t.values()) for k in ("runs", "success", "collisions")}
            for p, t in tables.items()
        },
        "clearance_drop_from_ideal": drops,
        "runtime_s": time.perf_counter() - started,
    }
    print(json.dumps(machine.rounded(out), indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
