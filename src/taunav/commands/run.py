"""``taunav run WORLD``: one closed-loop episode with its metrics, plots and camera video."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from taunav.commands.options import add_config_arguments, overrides_from_args

if TYPE_CHECKING:
    import argparse

__all__ = ["add_arguments", "main"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``taunav run``."""
    parser.add_argument("world", metavar="WORLD", help="bundled world id or path to a .yaml")
    parser.add_argument("--seed", type=int, default=0, help="episode seed (default 0)")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default out/run)")
    add_config_arguments(parser)
    parser.add_argument("--no-video", action="store_true", help="do not write camera.mp4")


def main(args: argparse.Namespace) -> int:
    """Run the episode; exit 0 whether or not the robot succeeded (that is data)."""
    from taunav.experiments.episode import run_config, run_episode

    config = run_config(overrides_from_args(args))
    out = Path("out/run") if args.out is None else args.out
    metrics = run_episode(args.world, seed=args.seed, config=config, out_dir=out,
                          video=not args.no_video)  # fmt: skip
    summary = {k: metrics.to_json()[k] for k in ("world", "seed", "success", "outcome",
                                                  "collided", "goal_reached", "time_s", "spl",
                                                  "min_clearance_m",
                                                  "centreline_rms_m")}  # fmt: skip
    print(json.dumps(summary), file=sys.stdout)
    print(f"wrote {out}/", file=sys.stderr)
    return 0
