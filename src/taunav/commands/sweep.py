"""``taunav sweep``: closed-loop episodes over worlds, seeds and configuration values.

Two forms share one parser (the first positional decides)::

    taunav sweep SPEC --out DIR [--jobs N] [--ray [ADDRESS]] [--resume] [--set KEY=VALUE ...]
    taunav sweep plot RESULTS [--out PNG] [--x KEY] [--y KEY] [--metric NAME ...]

The first runs the spec (see ``examples/sweeps/README.md``) locally in ``--jobs`` processes or
on Ray, writing ``DIR/results.jsonl`` (durable, one row per finished episode),
``DIR/results.csv`` and ``DIR/results.parquet``, and prints a summary table. The second draws
success rate and centreline RMS (or ``--metric``) over one swept key (lines) or two
(heatmap), with 95 % intervals over seeds. A spec file literally named ``plot`` is given as
``./plot``.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import argparse

__all__ = ["add_arguments", "main"]

_PLOT = "plot"
_RUN_ONLY = ("jobs", "ray", "resume", "set_options", "ray_timeout")
_PLOT_ONLY = ("x", "y", "metrics")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``taunav sweep`` and ``taunav sweep plot``."""
    parser.add_argument(
        "target",
        metavar="SPEC|plot",
        help="sweep spec (YAML) to run, or 'plot' to draw the results of a sweep",
    )
    parser.add_argument(
        "results",
        nargs="?",
        default=None,
        metavar="RESULTS",
        help="plot: a sweep folder or its results.csv / results.parquet / results.jsonl",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="run: the sweep folder (required); plot: the PNG (default RESULTS folder/sweep.png)",
    )
    parser.add_argument(
        "--jobs",
        type=int,
        default=None,
        help="worker processes (default 1); with --ray and no address, the local Ray CPUs",
    )
    parser.add_argument(
        "--ray",
        nargs="?",
        const="local",
        default=None,
        metavar="ADDRESS",
        help="run on Ray: a cluster address (HOST:PORT, ray://HOST:PORT, auto), or no address "
        "for a local instance started for the run (needs: pip install 'taunav[ray]')",
    )
    parser.add_argument(
        "--ray-timeout",
        type=float,
        default=None,
        metavar="S",
        help="seconds a Ray cluster at ADDRESS may take to answer (default 20)",
    )
    parser.add_argument(
        "--resume",
        action="store_true",
        help="continue the sweep in --out (same spec), skipping finished episodes",
    )
    parser.add_argument(
        "--set",
        dest="set_options",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="fixed configuration for every episode, over the spec's config (repeatable)",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--x", default=None, metavar="KEY", help="plot: swept key on the x axis")
    parser.add_argument(
        "--y", default=None, metavar="KEY", help="plot: second swept key (draws a heatmap)"
    )
    parser.add_argument(
        "--metric",
        dest="metrics",
        action="append",
        default=[],
        metavar="NAME",
        help="plot: a metric column (repeatable; default success and centreline_rms_m)",
    )


def _error(message: str) -> int:
    print(f"taunav sweep: error: {' '.join(str(message).split())}", file=sys.stderr)
    return 2


def _given(args: argparse.Namespace, name: str) -> bool:
    value = getattr(args, name, None)
    return bool(value) if isinstance(value, list | bool) else value is not None


def main(args: argparse.Namespace) -> int:
    """Run a sweep or draw its results; 0 on success, 2 for bad input, 130 on Ctrl-C."""
    from taunav.errors import TaunavError

    try:
        if args.target == _PLOT:
            return _plot(args)
        return _run(args)
    except TaunavError as exc:
        return _error(str(exc))
    except OSError as exc:  # an unwritable --out, a folder where a file should be, ...
        where = exc.filename if exc.filename is not None else args.out
        return _error(f"{where}: {exc.strerror or exc}")


def _run_args_problem(args: argparse.Namespace) -> str | None:
    """What is wrong with the arguments of the run form, or None."""
    if args.results is not None:
        return f"unexpected argument {args.results!r} (did you mean 'taunav sweep plot'?)"
    for name in _PLOT_ONLY:
        if _given(args, name):
            return f"--{name.rstrip('s')} is an option of 'taunav sweep plot'"
    if args.out is None:
        return "--out DIR is required: the folder for results.csv and results.parquet"
    if args.jobs is not None and args.jobs < 1:
        return f"--jobs: expected an integer >= 1, got {args.jobs}"
    if args.ray_timeout is not None and not args.ray_timeout > 0:
        return f"--ray-timeout: expected seconds > 0, got {args.ray_timeout}"
    return None


def _run(args: argparse.Namespace) -> int:
    from taunav.config import parse_set_options
    from taunav.experiments.sweep import (
        DEFAULT_RAY_TIMEOUT_S,
        Backend,
        SweepError,
        run_sweep,
    )
    from taunav.experiments.sweep.parse import load_sweep_spec
    from taunav.experiments.sweep.results import format_summary, summarise_groups

    problem = _run_args_problem(args)
    if problem is not None:
        return _error(problem)
    timeout_s = DEFAULT_RAY_TIMEOUT_S if args.ray_timeout is None else args.ray_timeout
    spec = load_sweep_spec(args.target, overrides=parse_set_options(args.set_options))
    backend = Backend.LOCAL if args.ray is None else Backend.RAY
    address = None if args.ray in (None, "local") else args.ray
    jobs = args.jobs or ((os.cpu_count() or 1) if backend is Backend.RAY else 1)
    try:
        outcome = run_sweep(
            spec, args.out, jobs=jobs, backend=backend, ray_address=address,
            ray_timeout_s=timeout_s, resume=args.resume, progress=not args.no_progress,
        )  # fmt: skip
    except SweepError as exc:
        print(f"taunav sweep: error: {' '.join(str(exc).split())}", file=sys.stderr)
        print(
            f"taunav sweep: finished episodes are saved in {args.out}; fix the cause and run "
            "again with --resume",
            file=sys.stderr,
        )
        return 1
    by = ["world", *spec.swept_keys()]
    if outcome.rows:
        print(format_summary(summarise_groups(outcome.rows, by=by), by=by))
    where = "on Ray" if backend is Backend.RAY else f"with --jobs {jobs}"
    wrote = (
        f"wrote {outcome.csv_path} and {outcome.parquet_path}"
        if outcome.csv_path is not None
        else "no results yet"
    )
    print(
        f"{outcome.ran} episodes in {outcome.wall_s:.1f} s wall time {where} "
        f"({outcome.resumed} done before, {len(outcome.rows)} of {outcome.total} now); {wrote}",
        file=sys.stderr,
    )
    if outcome.interrupted:
        print(
            f"taunav sweep: interrupted; {len(outcome.rows)} of {outcome.total} episodes are "
            "saved: run the same command with --resume to finish",
            file=sys.stderr,
        )
        return 130
    return 0


def _read_meta(folder: Path) -> dict[str, Any] | None:
    from taunav.experiments.sweep.results import SWEEP_JSON

    path = folder / SWEEP_JSON
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return None
    return data if isinstance(data, dict) else None


def _plot(args: argparse.Namespace) -> int:
    from taunav.errors import TaunavError
    from taunav.experiments.sweep.plot import (
        DEFAULT_METRICS,
        GAIN_KEYS,
        GainBoundary,
        gain_boundary_for_row,
        plot_sweep,
        swept_columns,
    )
    from taunav.experiments.sweep.results import read_results

    if args.results is None:
        return _error("plot needs RESULTS: a sweep folder or its results file")
    for name in _RUN_ONLY:
        if _given(args, name):
            option = "--set" if name == "set_options" else f"--{name.replace('_', '-')}"
            return _error(f"{option} is an option of running a sweep, not of 'plot'")
    source = Path(args.results)
    folder = source if source.is_dir() else source.parent
    rows = read_results(source)
    meta = _read_meta(folder)
    leading = ("task_key", "world", "seed")
    if meta is not None and isinstance(meta.get("columns"), list):
        columns = [c for c in meta["columns"] if c not in leading]
    else:
        columns = swept_columns(rows, [c for c in rows[0] if c not in leading]) if rows else []
    varying = swept_columns(rows, columns)
    x = args.x or (varying[0] if varying else None)
    if x is None:
        return _error(f"{source}: no swept key varies in the results; give --x KEY")
    y = args.y
    if y is None and args.x is None and len(varying) >= 2:
        y = varying[1]
    boundary = None
    if meta is not None and {x, y} == set(GAIN_KEYS):

        def boundary(panel: Any) -> GainBoundary | None:
            try:
                return gain_boundary_for_row(meta, panel[0])
            except TaunavError as exc:
                print(f"taunav sweep plot: no boundary for {panel[0].get('world')}: {exc}",
                      file=sys.stderr)  # fmt: skip
                return None

    out = args.out if args.out is not None else folder / "sweep.png"
    path = plot_sweep(
        rows, out, x=x, y=y, metrics=tuple(args.metrics) or DEFAULT_METRICS, columns=columns,
        boundary=boundary,
        title=None if meta is None else f"sweep {meta.get('spec', {}).get('name', '')}: "
        f"{len(rows)} episodes, 95 % intervals over seeds",
    )  # fmt: skip
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    import argparse as _argparse

    _parser = _argparse.ArgumentParser(prog="taunav sweep")
    add_arguments(_parser)
    sys.exit(main(_parser.parse_args()))
