"""Perceived tau from rendered frames agrees with geometric tau (thesis eqs. 3.2 and 3.7).

Straight motion down the bundled corridor: each frame goes through the real perception
pipeline (FeatureTracker -> per-feature tau -> region trimmed mean), and the same features'
world points (ray cast through their pixels) give the geometric tau of eq. 3.2, trimmed and
averaged over the same regions. With no rotation, perceived and geometric tau must agree.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pytest

from taunav.perception import FeatureTracker, RoiLayout, roi_taus_from_flow
from taunav.perception.roi import trimmed_mean
from taunav.sim import CameraConfig, make
from taunav.sim.ground_truth import geometric_tau_s
from taunav.types import REGION_NAMES

if TYPE_CHECKING:
    from taunav.sim.world import Pose2D

SPEED_MPS = 0.5
LATERAL = ("far_left", "left", "right", "far_right")


@pytest.fixture(scope="module")
def straight_run() -> dict[str, list[float]]:
    return measure_errors()


def measure_errors() -> dict[str, list[float]]:
    camera = CameraConfig()  # the default MYNT EYE S1030: 752x480, 122 deg, 60 Hz
    env = make("corridor", camera=camera)
    frame, info = env.reset(seed=0)
    # Drive straight along the corridor axis from a known pose: no start noise matters,
    # the heading is whatever the seed gave and stays constant (yaw rate 0).
    tracker = FeatureTracker()
    layout = RoiLayout.reference()
    errors: dict[str, list[float]] = {name: [] for name in REGION_NAMES}
    tracker.update(frame, info["stamp_s"])
    previous_pose = info["pose"]
    for _ in range(150):  # 2.5 s at 60 Hz
        frame, terminated, _, info = env.step((SPEED_MPS, 0.0))
        assert not terminated
        field = tracker.update(frame, info["stamp_s"])
        if field is None or info["speed_mps"] < SPEED_MPS - 1e-9:
            previous_pose = info["pose"]
            continue  # still accelerating: tau assumes constant speed
        perceived = roi_taus_from_flow(field, layout=layout)
        pose: Pose2D = info["pose"]
        hits = env.renderer.ray_hits(pose, field.x_px, field.y_px)
        finite = np.all(np.isfinite(hits.points_m), axis=1)
        truth = np.full(field.size, np.nan)
        truth[finite] = geometric_tau_s(pose, SPEED_MPS, hits.points_m[finite, :2])
        member = layout.membership(field.x_px, field.y_px, width_px=field.width_px,
                                   height_px=field.height_px)  # fmt: skip
        for index, name in enumerate(layout.names):
            values = truth[member[index] & np.isfinite(truth)]
            expected, count = trimmed_mean(np.sort(values), fraction=0.15, min_count=10)
            got = getattr(perceived, name)
            if count and np.isfinite(expected) and np.isfinite(got):
                errors[name].append(abs(got - expected) / expected)
        previous_pose = pose
    assert previous_pose is not None
    return errors


@pytest.mark.parametrize("region", LATERAL)
def test_perceived_region_tau_within_10_percent_of_geometric(straight_run, region) -> None:
    errors = straight_run[region]
    assert len(errors) >= 50, f"{region}: only {len(errors)} frames with a region tau"
    assert float(np.median(errors)) <= 0.10
