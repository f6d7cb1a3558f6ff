"""CI-sized closed loop of continuous sensing with IMU derotation (issue 15 item 1)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from taunav.config import run_config
from taunav.experiments.episode import run_episode

if TYPE_CHECKING:
    from taunav.viewer.observer import ObservedFrame


class Readings:
    """The yaw rate readings the run handed the pipeline, frame by frame."""

    def __init__(self) -> None:
        self.rates: list[float | None] = []
        self.phases: set[str] = set()

    def start(self, **_: Any) -> None:
        """Nothing to set up."""

    def frame(self, frame: ObservedFrame) -> None:
        """Keep the reading and the phase."""
        self.rates.append(frame.yaw_rate_radps)
        self.phases.add(frame.step.phase.value)


def test_continuous_derotated_corridor_reaches_the_goal() -> None:
    # The turn threshold of the thesis's reference (3 s): the 6 s default was validated for the
    # Sense-Perceive-Act cycle. Continuous sensing classifies every frame, and at 6 s this run
    # reads turns in the straight corridor, stops three times (the recovery's wait and creep)
    # and reaches the goal at 32.2 s instead of 27.8 s (docs/scenes.md).
    config = run_config({
        "camera.width_px": 188, "camera.height_px": 120,
        "spa.enabled": False, "perception.derotation": "imu",
        "scene.turn_centre_tau_s": 3.0,
    })  # fmt: skip
    readings = Readings()
    metrics = run_episode("corridor", seed=0, config=config, observer=readings, plots=False)
    assert metrics.success
    assert not metrics.collided
    assert readings.phases == {"continuous"}  # it never stopped to sense
    assert all(rate is not None for rate in readings.rates)  # every frame had a gyro reading
