"""``taunav run WORLD``: one closed-loop episode with its metrics, plots and camera video.

``--viewer`` streams the episode live to a Rerun viewer and ``--viewer-out FILE.rrd`` records
it for later (both together do both; docs/viewer.md); neither changes the run.
"""

from __future__ import annotations

import contextlib
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from taunav.commands.options import add_config_arguments, overrides_from_args

if TYPE_CHECKING:
    import argparse
    from collections.abc import Iterator

    from taunav.viewer import FrameObserver

__all__ = ["add_arguments", "add_viewer_arguments", "main", "viewer_from_args"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``taunav run``."""
    parser.add_argument("world", metavar="WORLD", help="bundled world id or path to a .yaml")
    parser.add_argument("--seed", type=int, default=0, help="episode seed (default 0)")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default out/run)")
    add_config_arguments(parser)
    parser.add_argument("--no-video", action="store_true", help="do not write camera.mp4")
    add_viewer_arguments(parser)


def add_viewer_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare ``--viewer`` and ``--viewer-out FILE.rrd`` (also used by ``taunav replay``)."""
    parser.add_argument(
        "--viewer",
        action="store_true",
        help="stream to a Rerun viewer, started unless one is open (needs rerun-sdk)",
    )
    parser.add_argument(
        "--viewer-out", type=Path, default=None, metavar="FILE.rrd",
        help="record what --viewer shows to FILE.rrd, for `rerun FILE.rrd` (needs rerun-sdk)",
    )  # fmt: skip


@contextlib.contextmanager
def viewer_from_args(
    args: argparse.Namespace, *, recording_name: str, floor_plan: bool
) -> Iterator[FrameObserver | None]:
    """The Rerun logger that ``--viewer`` / ``--viewer-out`` ask for, or None without them.

    Raises:
        ViewerError: rerun-sdk is not installed (one line: how to install it), no display for
            ``--viewer``, or ``--viewer-out`` is not a ``.rrd`` file name.
    """
    if not args.viewer and args.viewer_out is None:
        yield None
        return
    from taunav.viewer import require_rerun

    require_rerun("--viewer" if args.viewer else "--viewer-out")
    from taunav.viewer.rerun_log import open_rerun

    with open_rerun(spawn=args.viewer, save_path=args.viewer_out, recording_name=recording_name,
                    floor_plan=floor_plan) as logger:  # fmt: skip
        yield logger


def main(args: argparse.Namespace) -> int:
    """Run the episode; exit 0 whether or not the robot succeeded (that is data)."""
    from taunav.experiments.episode import run_config, run_episode

    config = run_config(overrides_from_args(args))
    out = Path("out/run") if args.out is None else args.out
    name = f"taunav run {args.world}, seed {args.seed}"
    with viewer_from_args(args, recording_name=name, floor_plan=True) as observer:
        metrics = run_episode(args.world, seed=args.seed, config=config, out_dir=out,
                              video=not args.no_video, observer=observer)  # fmt: skip
    summary = {k: metrics.to_json()[k] for k in ("world", "seed", "success", "outcome",
                                                  "collided", "goal_reached", "time_s", "spl",
                                                  "min_clearance_m",
                                                  "centreline_rms_m")}  # fmt: skip
    print(json.dumps(summary), file=sys.stdout)
    print(f"wrote {out}/", file=sys.stderr)
    if args.viewer_out is not None:
        print(f"wrote {args.viewer_out}", file=sys.stderr)
    return 0
