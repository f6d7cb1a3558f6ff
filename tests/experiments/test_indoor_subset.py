"""Closed loop under an ordinary indoor camera, in every CI run (issue #12).

Three worlds that exercise each part of the controller, the straight corridor (Tau Balancing
with a far, noisy centre), the L turn (a turn whose opening empties a side) and the central
obstacle (the obstacle manoeuvre), drive with ``sensor.profile=indoor``: noise 5 gray levels,
gain jitter 0.08, 1/120 s exposure, 3 % dropped frames, shading and vignetting
(docs/sensor.md). They run at 376x240 and 60 Hz, the resolution of the acceptance matrix. At that
resolution the noise is hardest on perception, since the flows are half those at 752x480 and
the noise is the same. Before the tracker's noise measures (docs/perception.md) the L turn
collided in both of seeds 0 and 1, and the corridor's centreline RMS was 0.51 m instead of
0.01 m. The full tables come from ``benchmarks/profiles.py``.
"""

from __future__ import annotations

import math

import pytest

from taunav.experiments.episode import run_config, run_episode

INDOOR = {"sensor.profile": "indoor", "camera.width_px": 376, "camera.height_px": 240}


@pytest.mark.parametrize("world", ["corridor", "l-turn", "central-obstacle"])
def test_indoor_camera_reaches_the_goal(world: str) -> None:
    metrics = run_episode(world, seed=0, config=run_config(INDOOR), plots=False)
    assert metrics.outcome == "goal", f"{world}: {metrics.outcome}"
    assert not metrics.collided
    assert metrics.min_clearance_m > 0.1
    assert math.isfinite(metrics.centreline_rms_m)
    if world == "corridor":
        # No phantom obstacle swerves: the robot stays on the centreline.
        assert metrics.centreline_rms_m < 0.1
