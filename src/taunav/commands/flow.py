"""``taunav flow INPUT``: the perception pipeline on a video file, a folder of images or a bag.

Writes to ``--out`` (default ``out/flow``):

- ``taus.csv``: one row per frame after the first, columns ``frame, stamp_s, tau_far_left_s,
  tau_left_s, tau_centre_s, tau_right_s, tau_far_right_s, n_far_left, n_left, n_centre,
  n_right, n_far_right`` (DESIGN.md section 7); an empty tau cell is a missing region, and a
  frame without flow (a skipped stamp, a size change) has every tau empty and zero counts.
- ``annotated.mp4``: every frame with its flow vectors, features coloured by tau, the regions
  and their taus (:func:`taunav.perception.annotate_frame`).

Both files appear whole or not at all.

Perception is configured as in ``taunav run``: ``--config FILE`` and ``--set KEY=VALUE`` take
every key of the run configuration; the ``perception.*``, ``tau.*`` and ``layout`` keys apply
here (the others are validated, then reported as not used). ``--camera-info FILE.yaml`` gives
the principal point (and, with ``--undistort``, the distortion) of a calibrated camera.
"""

from __future__ import annotations

import contextlib
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

from taunav.commands.options import add_config_arguments, overrides_from_args
from taunav.errors import ConfigError, InputError, TaunavError

if TYPE_CHECKING:
    import argparse
    from collections.abc import Iterator

    import numpy as np
    import numpy.typing as npt

    from taunav.experiments.episode import RunConfig
    from taunav.perception.intrinsics import CameraIntrinsics
    from taunav.types import RoiTaus

__all__ = ["CSV_COLUMNS", "add_arguments", "main"]

#: Columns of taus.csv (DESIGN.md section 7, contract).
CSV_COLUMNS = (
    "frame",
    "stamp_s",
    "tau_far_left_s",
    "tau_left_s",
    "tau_centre_s",
    "tau_right_s",
    "tau_far_right_s",
    "n_far_left",
    "n_left",
    "n_centre",
    "n_right",
    "n_far_right",
)

_FALLBACK_FPS = 30.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``taunav flow``."""
    parser.add_argument("input", metavar="INPUT", help="video file or folder of images")
    parser.add_argument(
        "--out", default="out/flow", metavar="DIR", help="output folder (default: out/flow)"
    )
    parser.add_argument(
        "--fps",
        default=None,
        metavar="F",
        help="frame rate; required for an image folder, overrides a video's own rate",
    )
    parser.add_argument(
        "--principal-point",
        default=None,
        metavar="CX,CY",
        help="origin of tau in pixels (default: the image centre ((W-1)/2, (H-1)/2))",
    )
    parser.add_argument(
        "--mode",
        choices=("thesis", "tracked"),
        default=None,
        help="thesis: re-detect features every frame; tracked (default): keep tracks "
        "(the same as --set perception.mode=...)",
    )
    parser.add_argument(
        "--camera-info",
        type=Path,
        default=None,
        metavar="FILE.yaml",
        help="camera calibration (ROS camera_calibration or CameraInfo YAML, or OpenCV "
        "calibration YAML): principal point and distortion",
    )
    parser.add_argument(
        "--undistort",
        action="store_true",
        help="undistort feature positions with the calibration's distortion coefficients",
    )
    add_config_arguments(parser)
    parser.add_argument(
        "--image-topic",
        default=None,
        metavar="TOPIC",
        help="image topic when INPUT is a bag (default: /front/image_raw or the only one)",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")


#: Endings of bag files (a rosbag2 folder is recognised by its metadata.yaml).
BAG_SUFFIXES = frozenset({".bag", ".mcap", ".db3"})


def is_bag(path: Path) -> bool:
    """Whether ``path`` names a ROS 1 / ROS 2 bag rather than a video or an image folder."""
    if path.is_dir():
        return (path / "metadata.yaml").is_file()
    return path.suffix.lower() in BAG_SUFFIXES


def _bag_frames(path: Path, topic: str | None) -> Iterator[tuple[npt.NDArray[np.generic], float]]:
    from taunav.io.bags import iter_bag_images

    for stamp_s, frame in iter_bag_images(path, topic=topic):
        yield frame, stamp_s


def _parse_fps(text: str | None) -> float | None:
    if text is None:
        return None
    try:
        fps = float(text)
    except ValueError:
        fps = math.nan
    if not (math.isfinite(fps) and fps > 0.0):
        msg = f"--fps: expected a positive frame rate, got {text!r}"
        raise InputError(msg)
    return fps


def _parse_principal_point(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    parts = text.split(",")
    try:
        cx, cy = (float(p) for p in parts)
    except ValueError:
        cx = cy = math.nan
    if not (math.isfinite(cx) and math.isfinite(cy)):
        msg = f"--principal-point: expected CX,CY in pixels (e.g. 375.5,239.5), got {text!r}"
        raise InputError(msg)
    return cx, cy


def _format_row(frame: int, stamp_s: float, taus: RoiTaus | None) -> str:
    if taus is None:
        cells = [""] * 5 + ["0"] * 5
    else:
        cells = ["" if math.isnan(v) else repr(float(v)) for v in taus.as_array()]
        cells += [str(n) for n in taus.counts]
    return ",".join([str(frame), repr(float(stamp_s)), *cells])


#: The sections of the run configuration that ``taunav flow`` uses.
FLOW_SECTIONS = frozenset({"perception", "tau", "layout"})


def _perception_overrides(args: argparse.Namespace) -> dict[str, object]:
    overrides = dict(overrides_from_args(args))
    if args.mode is not None:
        given = overrides.get("perception.mode")
        if given is not None and str(given).lower() != args.mode:
            msg = f"--mode {args.mode} contradicts perception.mode={given}"
            raise ConfigError(msg)
        overrides["perception.mode"] = args.mode
    return overrides


class _Setup(NamedTuple):
    config: RunConfig
    principal_point: tuple[float, float] | None
    intrinsics: CameraIntrinsics | None


def _setup(args: argparse.Namespace) -> _Setup:
    """The configuration, principal point and intrinsics the options ask for."""
    from taunav.experiments.episode import run_config
    from taunav.perception.intrinsics import load_intrinsics_yaml

    overrides = _perception_overrides(args)
    config = run_config(overrides)
    unused = sorted({k for k in overrides if k.split(".", 1)[0] not in FLOW_SECTIONS})
    if unused:
        print(f"taunav flow: note: not used by flow: {', '.join(unused)}", file=sys.stderr)
    principal_point = _parse_principal_point(args.principal_point)
    intrinsics = None if args.camera_info is None else load_intrinsics_yaml(args.camera_info)
    if args.undistort and intrinsics is None:
        msg = "--undistort needs --camera-info FILE.yaml"
        raise InputError(msg)
    if principal_point is not None and intrinsics is not None:
        msg = "--principal-point and --camera-info both set the principal point: give one"
        raise InputError(msg)
    return _Setup(config, principal_point, intrinsics)


def main(args: argparse.Namespace) -> int:
    """Run ``taunav flow``; 0 on success, 2 with one line on stderr for bad input."""
    try:
        return _run(args)
    except TaunavError as exc:
        print(f"taunav flow: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        where = exc.filename if exc.filename is not None else args.out
        print(f"taunav flow: error: {where}: {exc.strerror or exc}", file=sys.stderr)
        return 2


def _open_input(
    args: argparse.Namespace, out: Path
) -> tuple[Iterator[tuple[npt.NDArray[np.generic], float]], float]:
    """The frames of INPUT and the annotated video's rate; checks INPUT and ``--out``."""
    from taunav.io.video import iter_frames, video_fps

    source = Path(args.input)
    fps = _parse_fps(args.fps)
    if out.exists() and not out.is_dir():
        msg = f"--out {out}: exists and is not a folder"
        raise InputError(msg)
    if not source.exists():
        msg = f"{source}: no such file or folder"
        raise InputError(msg)
    if is_bag(source):
        # Bags carry their own stamps; the video's rate only paces the annotated MP4.
        return _bag_frames(source, args.image_topic), fps or _FALLBACK_FPS
    video_rate = fps or (None if source.is_dir() else video_fps(source)) or _FALLBACK_FPS
    return iter_frames(source, fps=fps), video_rate


def _run(args: argparse.Namespace) -> int:
    import cv2  # heavy imports stay out of `taunav --help`
    import numpy as np
    from tqdm import tqdm

    from taunav.io.atomic import atomic_path
    from taunav.io.video import VideoWriter
    from taunav.perception import FeatureTracker, RoiLayout, annotate_frame, roi_taus_from_flow
    from taunav.perception.intrinsics import undistort_flow

    setup = _setup(args)
    config, principal_point, intrinsics = setup.config, setup.principal_point, setup.intrinsics
    out = Path(args.out)
    frame_source, video_rate = _open_input(args, out)

    tracker = FeatureTracker(config=config.perception)
    layout = RoiLayout.preset(config.layout)
    rows = [",".join(CSV_COLUMNS)]
    with contextlib.ExitStack() as stack:
        frames = stack.enter_context(
            tqdm(
                frame_source,
                desc="taunav flow",
                unit="frame",
                file=sys.stderr,
                disable=bool(args.no_progress),
                delay=1.0,  # short inputs finish before a bar would appear
            )
        )
        writer: VideoWriter | None = None
        for index, (frame, stamp_s) in enumerate(frames):
            field = tracker.update(frame, stamp_s)
            taus = None
            centre = principal_point
            if intrinsics is not None:
                centre = intrinsics.principal_point_px(width=frame.shape[1], height=frame.shape[0])
            if field is not None:
                if args.undistort and intrinsics is not None:
                    field = undistort_flow(field, intrinsics)
                taus = roi_taus_from_flow(
                    field, layout=layout, principal_point_px=centre, config=config.tau
                )
            if index > 0:
                rows.append(_format_row(index, stamp_s, taus))
            image: npt.NDArray[np.uint8] = annotate_frame(
                frame, field, taus, layout=layout, principal_point_px=centre
            )
            if writer is None:
                height, width = image.shape[:2]
                out.mkdir(parents=True, exist_ok=True)
                writer = stack.enter_context(
                    VideoWriter(out / "annotated.mp4", fps=video_rate, size_px=(width, height))
                )
            if (image.shape[1], image.shape[0]) != writer.size_px:
                # The video keeps the first frame's size; later sizes are scaled to it.
                resized = cv2.resize(image, writer.size_px, interpolation=cv2.INTER_AREA)
                image = np.asarray(resized, dtype=np.uint8)
            writer.write(image)
        out.mkdir(parents=True, exist_ok=True)
        with atomic_path(out / "taus.csv") as tmp:
            tmp.write_text("\n".join(rows) + "\n", encoding="utf-8")
    stats = tracker.stats
    print(
        f"taunav flow: {stats.frames} frames, {len(rows) - 1} rows, "
        f"{stats.skipped_stamps} skipped -> {out / 'taus.csv'}, {out / 'annotated.mp4'}"
    )
    return 0
