"""Region tau of a tracker against the geometric tau (eq. 3.2) behind its own features.

For every flow field a sense phase pools, the ray through each feature's position is cast
with :meth:`taunav.sim.camera.Renderer.ray_hits` at the pose of the field's frame; in straight
motion the geometric tau of that world point is its depth along the optical axis over the
speed (eq. 3.2). Those taus go through the very same pooling as the perceived ones (a
:class:`TauAccumulator` over the same features, regions, trim and minimum count, fed with
velocities ``(p - c) / tau_g`` whose ``|p| / |p_dot|`` is tau_g), so the two region taus of a
sense phase differ only by the flow's error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from lib.sequences import SPEED_MPS
from taunav.perception import FeatureTracker, TrackerConfig
from taunav.perception.accumulate import TauAccumulator
from taunav.perception.tau import tau_from_flow
from taunav.types import REGION_NAMES, FlowField

if TYPE_CHECKING:
    from lib.sequences import Sequence
    from taunav.sim.renderer import Renderer

LATERAL = ("far_left", "left", "right", "far_right")


@dataclass(frozen=True)
class PhaseTaus:
    """Perceived and geometric region taus of one sense phase, REGION_NAMES order, s."""

    perceived_s: np.ndarray
    geometric_s: np.ndarray


def track(frames: list[np.ndarray], config: TrackerConfig) -> list[FlowField | None]:
    """Every frame through a fresh tracker at 60 Hz stamps."""
    tracker = FeatureTracker(config=config)
    return [tracker.update(frame, k / 60.0) for k, frame in enumerate(frames)]


def geometric_field(field: FlowField, renderer: Renderer, sequence: Sequence, k: int,
                    principal_point_px: tuple[float, float]) -> FlowField:  # fmt: skip
    """The field's features with velocities whose tau is the geometric tau of their point."""
    hits = renderer.ray_hits(sequence.poses[k], field.x_px, field.y_px)
    tau_g = hits.depth_m / SPEED_MPS
    perceived = tau_from_flow(field, principal_point_px=principal_point_px).valid
    keep = perceived & np.isfinite(tau_g) & (tau_g > 0.0)
    cx, cy = principal_point_px
    x, y, tau = field.x_px[keep], field.y_px[keep], tau_g[keep]
    return FlowField(field.width_px, field.height_px, field.dt_s, x, y, (x - cx) / tau,
                     (y - cy) / tau, stamp_s=field.stamp_s)  # fmt: skip


def phase_taus(fields: list[FlowField | None], renderer: Renderer, sequence: Sequence,
               principal_point_px: tuple[float, float]) -> list[PhaseTaus]:  # fmt: skip
    """Perceived and geometric region taus of every sense window of the sequence."""
    out = []
    for window in sequence.windows:
        perceived = TauAccumulator(principal_point_px=principal_point_px)
        geometric = TauAccumulator(principal_point_px=principal_point_px)
        for k in window:
            field = fields[k]
            if field is None:
                continue
            perceived.add(field)
            geometric.add(geometric_field(field, renderer, sequence, k, principal_point_px))
        out.append(PhaseTaus(perceived.result().as_array(), geometric.result().as_array()))
    return out


def summarise(phases: list[PhaseTaus]) -> dict[str, object]:
    """Median / p90 relative error over (phase, region) pairs valid in both; lateral validity."""
    errors = []
    per_region: dict[str, list[float]] = {name: [] for name in REGION_NAMES}
    lateral_ok = 0
    index = {name: i for i, name in enumerate(REGION_NAMES)}
    for phase in phases:
        both = ~np.isnan(phase.perceived_s) & ~np.isnan(phase.geometric_s)
        rel = np.abs(phase.perceived_s - phase.geometric_s) / np.abs(phase.geometric_s)
        for name, i in index.items():
            if both[i]:
                errors.append(float(rel[i]))
                per_region[name].append(float(rel[i]))
        lateral_ok += all(not math.isnan(phase.perceived_s[index[n]]) for n in LATERAL)
    values = np.asarray(errors)
    lateral = np.asarray([e for name in LATERAL for e in per_region[name]])
    return {
        "sense_phases": len(phases),
        "region_samples": int(values.size),
        "rel_error_median": float(np.median(values)) if values.size else math.nan,
        "rel_error_p90": float(np.percentile(values, 90)) if values.size else math.nan,
        "lateral_rel_error_median": float(np.median(lateral)) if lateral.size else math.nan,
        "lateral_rel_error_p90": float(np.percentile(lateral, 90)) if lateral.size else math.nan,
        "rel_error_median_by_region": {
            n: (float(np.median(v)) if v else None) for n, v in per_region.items()
        },
        "lateral_all_valid_fraction": lateral_ok / max(1, len(phases)),
    }
