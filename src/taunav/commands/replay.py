"""``taunav replay BAG``: perception and the controller on a recorded bag -> MCAP + plots.

Reads the camera topic of a ROS 1 ``.bag`` or a ROS 2 bag (rosbag2 folder, ``.mcap``, ``.db3``),
runs the combined node on the recorded stamps and writes to ``--out`` (default ``out/replay``):
``replay.mcap`` (/optical_flow, /tau_values, /jackal_velocity_controller/cmd_vel and the
annotated /taunav/debug_image, viewable in Foxglove), ``taus.csv`` and ``timeline.png``
(:mod:`taunav.experiments.replay`). ``--viewer`` streams the replay live to a Rerun viewer and
``--viewer-out FILE.rrd`` records it (docs/viewer.md). Prints a JSON summary on stdout; what the
node logs goes to stderr. Exit 2, with one line, for a missing or truncated bag, a missing topic
(listing the bag's image topics), bad options, or a viewer flag without rerun-sdk.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from taunav.commands.options import add_config_arguments, overrides_from_args
from taunav.commands.run import add_viewer_arguments, viewer_from_args
from taunav.errors import TaunavError

if TYPE_CHECKING:
    import argparse

__all__ = ["add_arguments", "main"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``taunav replay``."""
    parser.add_argument("bag", metavar="BAG", help=".bag, .mcap, .db3 file or rosbag2 folder")
    parser.add_argument(
        "--image-topic",
        default=None,
        metavar="T",
        help="camera topic (default: /front/image_raw if present, else the only image topic)",
    )
    parser.add_argument(
        "--out", type=Path, default=Path("out/replay"), metavar="DIR",
        help="output folder (default: out/replay)",
    )  # fmt: skip
    parser.add_argument(
        "--camera-info",
        type=Path,
        default=None,
        metavar="FILE.yaml",
        help=(
            "camera calibration (ROS camera_calibration YAML): principal point, distortion, and "
            "the field of view the controller's gains are scaled for"
        ),
    )
    parser.add_argument(
        "--undistort",
        action="store_true",
        help="undistort feature positions with the calibration's distortion coefficients",
    )
    add_config_arguments(parser)
    parser.add_argument(
        "--debug-hz",
        default=None,
        metavar="HZ",
        help="most annotated debug images per second of bag time (default: every frame; 0: none)",
    )
    parser.add_argument("--no-plot", action="store_true", help="do not write timeline.png")
    add_viewer_arguments(parser)


def _rate(text: str | None) -> float | None:
    from taunav.errors import InputError

    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        msg = f"--debug-hz {text!r}: expected a number of images per second"
        raise InputError(msg) from None


def main(args: argparse.Namespace) -> int:
    """Replay the bag; 0 on success, 2 (one line on stderr) for bad files or options."""

    def warn(text: str) -> None:
        print(f"taunav replay: warning: {text}", file=sys.stderr)

    try:
        from taunav.experiments.episode import run_config
        from taunav.experiments.replay import replay_bag
        from taunav.perception.intrinsics import load_intrinsics_yaml

        config = run_config(overrides_from_args(args))
        intrinsics = None if args.camera_info is None else load_intrinsics_yaml(args.camera_info)
        if args.undistort and intrinsics is None:
            warn("--undistort needs --camera-info FILE.yaml; features are not undistorted")
        debug_hz = _rate(args.debug_hz)
        name = f"taunav replay {Path(args.bag).name}"
        with viewer_from_args(args, recording_name=name, floor_plan=False) as observer:
            summary = replay_bag(
                args.bag, out_dir=args.out, image_topic=args.image_topic, config=config,
                intrinsics=intrinsics, undistort=args.undistort, debug_hz=debug_hz,
                plots=not args.no_plot, log=warn, observer=observer,
            )  # fmt: skip
    except TaunavError as exc:
        print(f"taunav replay: error: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(summary.to_json()), file=sys.stdout)
    print(f"wrote {args.out}/", file=sys.stderr)
    if args.viewer_out is not None:
        print(f"wrote {args.viewer_out}", file=sys.stderr)
    return 0
