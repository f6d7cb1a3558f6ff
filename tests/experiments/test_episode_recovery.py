"""Closed loop, rendered: a dead end ends as ``blocked``, sensor noise no longer deadlocks.

Reduced resolution (376x240, 30 Hz) as the suite check of the recovery; each episode takes a
few seconds of wall time.
"""

from __future__ import annotations

import json
from typing import Any

import pytest

from taunav.experiments.episode import run_config, run_episode
from taunav.sim.world import World, world_from_dict

REDUCED = {"camera.width_px": 376, "camera.height_px": 240, "camera.rate_hz": 30.0}
#: The camera of the issue "Real cameras ... never deadlock": noise 5 gray levels, gain
#: jitter 0.08, 1/120 s exposure, 3 % dropped frames (no shading, vignetting or gamma).
NOISY = {
    "sensor.noise_std_gray": 5.0,
    "sensor.gain_jitter": 0.08,
    "sensor.exposure_s": 1.0 / 120.0,
    "sensor.drop_probability": 0.03,
}


def dead_end(*, length_m: float = 6.0, width_m: float = 3.0, limit_s: float = 60.0) -> World:
    """A corridor closed ``length_m`` ahead of the start; the goal lies beyond the end wall."""
    half = width_m / 2.0

    def texture(seed: int) -> dict[str, Any]:
        return {"kind": "bernoulli", "p": 0.05, "cell_m": 0.08, "seed": seed}

    return world_from_dict(
        {
            "name": "dead-end",
            "walls": [
                {
                    "points": [[-half, -1.0], [-half, length_m], [half, length_m], [half, -1.0]],
                    "texture": texture(1),
                },
                {"points": [[-half, -1.0], [half, -1.0]], "texture": texture(2)},
            ],
            "floor": {"texture": {"kind": "uniform", "gray": 100}},
            "ceiling": None,
            "start": {"x": 0.0, "y": 0.0, "theta_deg": 90.0},
            "start_noise": {"xy_m": 0.2, "theta_deg": 5.0},
            "goal": {"x": 0.0, "y": length_m + 5.0, "radius_m": 0.5},
            "time_limit_s": limit_s,
        },
        source="dead-end test",
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_dead_end_ends_blocked_before_the_time_limit(tmp_path, seed: int) -> None:
    metrics = run_episode(
        dead_end(), seed=seed, config=run_config(REDUCED), out_dir=tmp_path, plots=False
    )
    assert metrics.outcome == "blocked"
    assert metrics.blocked
    assert not metrics.collided
    assert not metrics.truncated
    # Its front stops about 0.3 m short of the end wall at 11 s; it gives up within the bound of
    # taunav.control.recovery (19.6 s), well before the 60 s limit.
    assert metrics.time_s < 40.0
    assert metrics.min_clearance_m > 0.1
    written = json.loads((tmp_path / "metrics.json").read_text(encoding="utf-8"))
    assert (written["outcome"], written["blocked"]) == ("blocked", True)


@pytest.mark.parametrize("seed", [0, 1])
def test_sensor_noise_in_the_straight_corridor_no_longer_deadlocks(seed: int) -> None:
    # Before: corners in the noise of the uniform far view gave small centre taus, the
    # obstacle scene fired, the emergency stop latched and the robot waited for the limit.
    config = run_config({**REDUCED, **NOISY})
    metrics = run_episode("corridor", seed=seed, config=config, plots=False)
    assert metrics.outcome == "goal"
    assert not metrics.collided
    assert metrics.time_s < 60.0


#: The tracker before its noise measures (docs/perception.md): no noise floors, no flow
#: significance, no exposure compensation, flow per frame; and no settle time.
OLD_PERCEPTION = {
    "perception.noise_eig_factor": 0.0,
    "perception.noise_fast_factor": 0.0,
    "perception.flow_significance": 0.0,
    "perception.exposure_compensation": False,
    "perception.flow_span_s": 0.0,
    "spa.settle_s": 0.0,
}
#: The controller without its recovery and plausibility test.
NO_RECOVERY = {"recovery.enabled": False, "recovery.confirm_count": 1, "sim.time_limit_s": 30.0}


def test_the_old_behaviour_deadlocked_under_the_same_noise() -> None:
    # The pin of the issue: with the old tracker, the recovery off and no plausibility test,
    # the same run stops for good at a phantom (outcome blocked by the trajectory rule: it
    # stood still for the last 10 s of the time limit).
    config = run_config({**REDUCED, **NOISY, **OLD_PERCEPTION, **NO_RECOVERY})
    metrics = run_episode("corridor", seed=0, config=config, plots=False)
    assert metrics.outcome == "blocked"
    assert metrics.truncated
    assert not metrics.goal_reached


def test_the_noise_measures_alone_remove_the_phantom() -> None:
    # The same run with today's tracker and still no recovery: the far centre's flow is below
    # LK's noise, so its cells give no taus, no obstacle is seen and the robot drives through.
    config = run_config({**REDUCED, **NOISY, **NO_RECOVERY, "sim.time_limit_s": 60.0})
    metrics = run_episode("corridor", seed=0, config=config, plots=False)
    assert metrics.outcome == "goal"
    assert not metrics.collided
