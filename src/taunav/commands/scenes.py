"""``taunav scenes WORLD ... --out DIR``: the scene classifier measured against the geometry.

Runs one closed-loop episode per world (``taunav run``'s, default controller, ``--seed``, the
configuration of ``--config`` / ``--set``) under each ``--profile`` (``sensor.profile``), labels
every perceive step from the world's geometry (:mod:`taunav.sim.scene_truth`) and compares the
classifier's raw decision and the controller's mode with it
(:mod:`taunav.experiments.scene_score`). Writes ``scenes.json`` (per profile: per world and
pooled confusion matrices, macro recall, event delays, every perceive step; the threshold
sweeps; no NaN) and ``confusion_<profile>.png`` and ``sweep_<profile>.png``. Runs one after the
other. Prints one JSON line per profile. Exit 2 with one line for an unknown world or profile
or a bad key.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from taunav.commands.options import add_config_arguments, overrides_from_args
from taunav.errors import InputError, TaunavError

if TYPE_CHECKING:
    import argparse

__all__ = ["add_arguments", "main"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``taunav scenes``."""
    parser.add_argument(
        "worlds", nargs="*", metavar="WORLD",
        help="bundled world ids or world .yaml files (default: every navigation world)",
    )  # fmt: skip
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    parser.add_argument(
        "--profile", action="append", dest="profiles", metavar="NAME", default=None,
        help="sensor.profile to run under; repeat for several (default: ideal and indoor)",
    )  # fmt: skip
    parser.add_argument("--seed", type=int, default=0, metavar="N", help="episode seed (default 0)")
    add_config_arguments(parser)
    parser.add_argument("--no-plots", action="store_true", help="write scenes.json only")


def main(args: argparse.Namespace) -> int:
    """Run ``taunav scenes``; 0 on success, 2 with one line on stderr for bad input."""
    try:
        return _run(args)
    except TaunavError as exc:
        print(f"taunav scenes: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        where = exc.filename if exc.filename is not None else args.out
        print(f"taunav scenes: error: {where}: {exc.strerror or exc}", file=sys.stderr)
        return 2


def _run(args: argparse.Namespace) -> int:
    from taunav.config import run_config
    from taunav.config.sensor import SensorProfile
    from taunav.errors import ConfigError, did_you_mean
    from taunav.experiments.scenes import study_scenes, summarise, write_study
    from taunav.experiments.suite import navigation_world_ids
    from taunav.sim.world import load_world

    overrides = overrides_from_args(args)
    config = run_config(overrides)
    profiles = args.profiles or ["ideal", "indoor"]
    known = [p.value for p in SensorProfile]
    for profile in profiles:
        if profile not in known:
            msg = f"--profile {profile!r}: expected one of {known}{did_you_mean(profile, known)}"
            raise ConfigError(msg)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        msg = f"--out {out}: exists and is not a folder"
        raise InputError(msg)
    worlds = [load_world(w) for w in (args.worlds or navigation_world_ids())]
    runs = study_scenes(worlds, overrides=overrides, profiles=profiles, seed=args.seed)
    document = summarise(runs, config=config)
    written = write_study(out, document, plots=not args.no_plots)
    for profile, data in document["profiles"].items():
        pooled = data["pooled"]
        summary = {
            "profile": profile,
            "worlds": len(data["worlds"]),
            "steps": pooled["steps"],
            "macro_recall_classified": round(pooled["macro_recall_classified"], 4),
            "macro_recall_mode": round(pooled["macro_recall_mode"], 4),
            "suggested": {s["key"]: s["best"] for s in data["sweep"]},
            "out": str(out),
            "files": [p.name for p in written],
        }
        print(json.dumps(summary, allow_nan=False))
    return 0
