"""A pillar crossing the corridor 3 m ahead at 0.3 m/s, at 188x120: the robot waits for it.

Before the yield (``movers.*``) the robot drove into the pillar in 10 of 10 seeds
(benchmarks/movers.py); with it the robot stands still while the pillar comes into its path and
goes on once it has gone by.
"""

from __future__ import annotations

import pytest

from taunav.config import RunConfig, apply_overrides
from taunav.experiments.episode import run_episode
from taunav.experiments.movers import mover_worlds

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("enabled", [True, False])
def test_the_robot_waits_for_a_crossing_pillar(enabled: bool) -> None:
    config = apply_overrides(
        RunConfig(),
        {"camera.width_px": 188, "camera.height_px": 120, "movers.enabled": enabled},
    )
    world = mover_worlds()["cross-d3-v0.3"]
    metrics = run_episode(world, seed=0, config=config, plots=False)
    # Without the yield the controller meets the pillar (the failure this fixes).
    assert metrics.outcome == ("goal" if enabled else "collision")
