"""Perception on real camera sequences: region fill rate, noise tracks, tau consistency.

Evaluation only: the sequences are not part of the repository (their licences do not allow
it). Give their folder with ``--data DIR``; it holds

- ``kitti-seq2/``: ``image_l/*.png`` (1241x376 gray, 10 Hz: a car driving about 1 m per frame),
  ``calib.txt`` (KITTI projection matrices: fx, cx, fy, cy from the first row) and
  ``poses.txt`` (one 3x4 camera-to-world pose per frame, z forward);
- ``realsense-office/``: ``rgb*.png`` (640x480 gray from an Intel RealSense D435 carried through
  an office, about 60 Hz) and ``rgb.txt`` (``interval filename`` per line: the frame intervals,
  including frames not shipped).

Each sequence goes through the pipeline's Flow and Tau stages (``taunav.pipeline``) for every
``--variant NAME:KEY=VALUE,...`` (keys are ``taunav run --set`` keys; ``default`` = the default
configuration, always included). Per sequence and variant:

- ``fill_per_frame``: per region, the fraction of flow frames whose per-frame region tau is
  valid (thesis 5.2: trim, average, missing below ``tau.min_count`` samples): what one
  TauValues message carries. ``lateral_all_per_frame``: all four lateral regions at once.
- ``fill_pooled``: the same for the pool of a sense window (``--window-s``, default 0.4 s =
  ``spa.alpha_s``): what the controller decides from.
- ``features_per_frame`` (median), ``fb_dropped_fraction`` (tracks the forward-backward check
  dropped over tracks followed), ``fps_cpu`` (Flow + Tau stages, this thread's CPU time).
- KITTI only, ``tau_consistency``: per feature followed from one flow frame to the next on the
  straight stretches of the poses (heading change below ``--straight-deg``, default 1 degree,
  per frame; the sequence turns 2.5 degrees per frame at its start and straightens out towards
  its end), the median of (tau(t) - tau(t + dt)) / dt, which is 1 for a static point approached
  at constant speed (tau = Z / v falls by dt per dt), with its interquartile range and the
  fraction of features within 0.5 of 1. ``tau_consistency_derotated``: the same with the
  camera's rotation between the frames (from the poses) taken out of each flow vector first,
  as eq. 3.7 assumes pure translation; ``tau_consistency_derotated_speed``: also allowing for
  the car's changing speed (from the poses; see :func:`consistency`).

Prints one JSON object.
"""

# ruff: noqa: E402 (the thread pools are pinned before numpy is imported)
from __future__ import annotations

from lib.machine import pin_threads_env

pin_threads_env()

import argparse
import dataclasses
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np
from scipy.spatial import cKDTree

from lib import machine
from taunav.config import RunConfig, run_config
from taunav.config.overrides import parse_set_options
from taunav.perception import TauAccumulator
from taunav.perception.roi import RoiLayout
from taunav.perception.tau import tau_from_flow
from taunav.pipeline.stages import FlowStage, TauStage

if TYPE_CHECKING:
    from taunav.types import FlowField

LATERAL = ("far_left", "left", "right", "far_right")


@dataclass(frozen=True)
class Sequence:
    """A real sequence: frames, stamps and what is known of the camera and its motion."""

    name: str
    files: tuple[Path, ...]
    stamps_s: tuple[float, ...]
    principal_point_px: tuple[float, float] | None
    straight: tuple[bool, ...] | None  # per frame: heading change to the next below threshold
    focal_px: float | None = None
    rotations: np.ndarray | None = None  # (N, 3, 3) camera-to-world rotations
    advance_m: np.ndarray | None = None  # (N,) forward displacement from the previous frame


def kitti(folder: Path, *, straight_deg: float) -> Sequence:
    """KITTI odometry frames with their calibration and poses."""
    files = tuple(sorted((folder / "image_l").glob("*.png")))
    first = (folder / "calib.txt").read_text(encoding="utf-8").split()
    p0 = (
        [float(v) for v in first[1:13]]
        if first[0].endswith(":")
        else [float(v) for v in first[:12]]
    )
    cx, cy = p0[2], p0[6]
    poses = np.loadtxt(folder / "poses.txt").reshape(-1, 3, 4)
    heading = np.arctan2(poses[:, 0, 2], poses[:, 2, 2])
    turn = np.abs(np.diff(np.unwrap(heading)))
    straight = (*tuple(bool(t < math.radians(straight_deg)) for t in turn), False)
    return Sequence(
        "kitti-seq2",
        files,
        tuple(0.1 * k for k in range(len(files))),
        (cx, cy),
        straight,
        focal_px=p0[0],
        rotations=poses[:, :, :3],
        # Along the previous frame's optical axis (column 2 of its rotation).
        advance_m=np.concatenate(
            ([math.nan], np.einsum("ij,ij->i", np.diff(poses[:, :, 3], axis=0), poses[:-1, :, 2]))
        ),
    )


def realsense(folder: Path) -> Sequence:
    """RealSense frames; stamps summed from the listed intervals (frames not shipped too)."""
    stamp, stamps, files = 0.0, [], []
    for line in (folder / "rgb.txt").read_text(encoding="utf-8").splitlines():
        if line.startswith("#") or not line.strip():
            continue
        interval, name = line.split()
        stamp += float(interval)
        path = folder / Path(name).name
        if path.exists():
            files.append(path)
            stamps.append(stamp)
    return Sequence("realsense-office", tuple(files), tuple(stamps), None, None)


def read_gray(path: Path) -> np.ndarray:
    image = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if image is None:
        sys.exit(f"real_data: cannot read image {path}")
    return image


def derotate(
    field: FlowField, rotation: np.ndarray, *, focal_px: float, point: tuple[float, float]
) -> FlowField:
    """The field without the flow of the camera's rotation ``rotation`` (previous -> current).

    The previous position q of each feature is rotated into the current camera's orientation
    (q' = K R K^-1 q, the infinite homography); what is left, x - q', is the flow of the
    translation alone, which is what eq. 3.7's tau assumes.
    """
    cx, cy = point
    qx = field.x_px - field.vx_pxps * field.dt_s
    qy = field.y_px - field.vy_pxps * field.dt_s
    rays = np.stack(((qx - cx) / focal_px, (qy - cy) / focal_px, np.ones_like(qx)))
    turned = rotation @ rays
    rx = cx + focal_px * turned[0] / turned[2]
    ry = cy + focal_px * turned[1] / turned[2]
    vx, vy = (field.x_px - rx) / field.dt_s, (field.y_px - ry) / field.dt_s
    return dataclasses.replace(field, vx_pxps=vx, vy_pxps=vy)


def consistency(
    prev: FlowField,
    cur: FlowField,
    point: tuple[float, float],
    *,
    taus_from: tuple[FlowField, FlowField] | None = None,
    advance_m: tuple[float, float] | None = None,
) -> np.ndarray:
    """(tau(t) - tau(t + dt)) / dt of the features of ``cur`` that ``prev`` also held.

    Features are matched on the fields as tracked; their taus come from ``taus_from`` (the
    same fields derotated) when given. With ``advance_m`` = (s(t), s(t + dt)), the forward
    displacements over the two fields' frame intervals, the ratio allows for a changing speed:
    the thesis's tau at the current position is Z(t - dt) dt / s(t) (tau = |p| / |p_dot| of a
    looming point), so (tau(t) s(t) - tau(t + dt) s(t + dt)) / (s(t) dt) is 1 at any speed.
    """
    if prev.size == 0 or cur.size == 0:
        return np.zeros(0)
    tau_prev = tau_from_flow(prev if taus_from is None else taus_from[0], principal_point_px=point)
    tau_cur = tau_from_flow(cur if taus_from is None else taus_from[1], principal_point_px=point)
    # A feature of cur started at x - v dt, where prev's flow put it (float32 on the wire).
    start = np.column_stack((cur.x_px - cur.vx_pxps * cur.dt_s, cur.y_px - cur.vy_pxps * cur.dt_s))
    distance, found = cKDTree(np.column_stack((prev.x_px, prev.y_px))).query(start)
    index = np.asarray(found, dtype=np.intp)
    both = (distance < 1e-2) & tau_cur.valid & tau_prev.valid[index]
    full_prev = np.full(prev.size, np.nan)
    full_prev[tau_prev.valid] = tau_prev.tau_s
    full_cur = np.full(cur.size, np.nan)
    full_cur[tau_cur.valid] = tau_cur.tau_s
    if advance_m is None:
        return np.asarray((full_prev[index[both]] - full_cur[both]) / cur.dt_s)
    s_prev, s_cur = advance_m
    ratio = (full_prev[index[both]] * s_prev - full_cur[both] * s_cur) / (s_prev * cur.dt_s)
    return np.asarray(ratio)


def evaluate(sequence: Sequence, config: RunConfig, *, window_s: float) -> dict[str, Any]:
    """Fill rates, feature counts, tracking drops and (KITTI) tau consistency."""
    layout = RoiLayout.preset(config.layout)
    frames = [read_gray(path) for path in sequence.files]
    flow = FlowStage(config.perception)
    tau = TauStage(layout=layout, config=config.tau, principal_point_px=sequence.principal_point_px)
    names = layout.names
    per_frame = dict.fromkeys(names, 0)
    lateral_all = 0
    pooled = dict.fromkeys(names, 0)
    pooled_all = 0
    windows = 0
    n_frames = 0
    features: list[int] = []
    ratios: list[np.ndarray] = []
    ratios_derotated: list[np.ndarray] = []
    ratios_speed: list[np.ndarray] = []
    pool = TauAccumulator(layout, config=config.tau)
    window_start: float | None = None
    previous: FlowField | None = None
    previous_derotated: FlowField | None = None
    cpu = time.thread_time()
    for k, (frame, stamp) in enumerate(zip(frames, sequence.stamps_s, strict=True)):
        field = flow.update(frame, stamp)
        if field is None:
            continue
        out = tau.update(field)
        n_frames += 1
        features.append(field.size)
        valid = {name: math.isfinite(out.frame_taus[name]) for name in names}
        for name in names:
            per_frame[name] += valid[name]
        lateral_all += all(valid[name] for name in LATERAL if name in valid)
        if window_start is None:
            window_start = stamp
        pool.add(out.samples)
        if stamp - window_start >= window_s - 1e-9:
            result = pool.result_regions()
            ok = {name: math.isfinite(result[name]) for name in names}
            for name in names:
                pooled[name] += ok[name]
            pooled_all += all(ok[name] for name in LATERAL if name in ok)
            windows += 1
            pool.reset()
            window_start = None
        point = tau.principal_point_px(width=field.width_px, height=field.height_px)
        derotated = None
        if sequence.rotations is not None and sequence.focal_px is not None:
            turn = sequence.rotations[k].T @ sequence.rotations[k - 1]
            derotated = derotate(field, turn, focal_px=sequence.focal_px, point=point)
        if sequence.straight is not None and previous is not None and sequence.straight[k - 1]:
            ratios.append(consistency(previous, field, point))
            if derotated is not None and previous_derotated is not None:
                pair = (previous_derotated, derotated)
                ratios_derotated.append(consistency(previous, field, point, taus_from=pair))
            if (
                derotated is not None
                and previous_derotated is not None
                and sequence.advance_m is not None
            ):
                advance = (float(sequence.advance_m[k - 1]), float(sequence.advance_m[k]))
                ratios_speed.append(
                    consistency(previous, field, point, taus_from=pair, advance_m=advance)
                )
        previous, previous_derotated = field, derotated
    cpu_s = time.thread_time() - cpu
    stats = flow.tracker.stats
    followed = stats.dropped_status + stats.dropped_fb + stats.dropped_outside + sum(features)
    report: dict[str, Any] = {
        "frames": n_frames,
        "fill_per_frame": {name: per_frame[name] / max(n_frames, 1) for name in names},
        "lateral_all_per_frame": lateral_all / max(n_frames, 1),
        "fill_pooled": {name: pooled[name] / max(windows, 1) for name in names},
        "lateral_all_pooled": pooled_all / max(windows, 1),
        "windows": windows,
        "features_per_frame": float(np.median(features)) if features else 0.0,
        "fb_dropped_fraction": stats.dropped_fb / max(followed, 1),
        "fps_cpu": len(frames) / cpu_s if cpu_s > 0 else None,
    }
    for key, found in (
        ("tau_consistency", ratios),
        ("tau_consistency_derotated", ratios_derotated),
        ("tau_consistency_derotated_speed", ratios_speed),
    ):
        if found:
            report[key] = summarise_ratios(np.concatenate(found))
    return report


def summarise_ratios(ratios: np.ndarray) -> dict[str, Any]:
    """Median, interquartile range and share within 0.5 of 1 of finite ratios."""
    r = ratios[np.isfinite(ratios)]
    if r.size == 0:
        return {"pairs": 0}
    q1, median, q3 = (float(v) for v in np.percentile(r, [25, 50, 75]))
    return {
        "median": median,
        "iqr": [q1, q3],
        "within_0_5": float(np.mean(np.abs(r - 1.0) <= 0.5)),
        "pairs": int(r.size),
    }


def parse_variant(text: str) -> tuple[str, dict[str, Any]]:
    name, _, keys = text.partition(":")
    options = [item for item in keys.split(",") if item]
    return name, parse_set_options(options)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=None, help="folder of the real sequences")
    parser.add_argument("--variant", action="append", default=[], metavar="NAME:KEY=VALUE,...")
    parser.add_argument("--window-s", type=float, default=0.4)
    parser.add_argument("--straight-deg", type=float, default=1.0)
    args = parser.parse_args()
    machine.one_core()
    if args.data is None:
        # make bench runs every script without arguments: say why nothing was measured.
        print(json.dumps({"skipped": "no --data DIR with kitti-seq2/ or realsense-office/"}))
        return 0
    sequences = []
    if (args.data / "kitti-seq2").is_dir():
        sequences.append(kitti(args.data / "kitti-seq2", straight_deg=args.straight_deg))
    if (args.data / "realsense-office").is_dir():
        sequences.append(realsense(args.data / "realsense-office"))
    if not sequences:
        print(f"real_data: no kitti-seq2/ or realsense-office/ under {args.data}", file=sys.stderr)
        return 2
    variants: list[tuple[str, dict[str, Any]]] = [("default", {})] + [
        parse_variant(v) for v in args.variant
    ]
    started = time.perf_counter()
    out: dict[str, Any] = {"machine": machine.machine(), "window_s": args.window_s, "results": {}}
    for sequence in sequences:
        out["results"][sequence.name] = {
            name: evaluate(sequence, run_config(keys), window_s=args.window_s)
            for name, keys in variants
        }
    out["runtime_s"] = time.perf_counter() - started
    print(json.dumps(machine.rounded(out), indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
