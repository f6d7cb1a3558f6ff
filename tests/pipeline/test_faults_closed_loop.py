"""Camera faults in closed loop (issue 14): no collision, a stop while blind, a resume after.

CI-sized: the corridor at 188x120, a fault from 2 s for 2.5 s (longer than the lost timeout,
so the robot must stop), 6.5 s per episode.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import pytest

from taunav.config import RunConfig, apply_overrides
from taunav.config.sensor import FaultKind, SensorConfig, SensorFault
from taunav.experiments.episode import run_episode

if TYPE_CHECKING:
    from taunav.viewer.observer import ObservedFrame

AT_S, DURATION_S = 2.0, 2.5
END_S = AT_S + DURATION_S


class Commands:
    """Records (stamp, speed, yaw rate) of every command of a run."""

    def __init__(self) -> None:
        self.rows: list[tuple[float, float, float]] = []

    def start(self, **_: Any) -> None:
        """Nothing to set up."""

    def frame(self, frame: ObservedFrame) -> None:
        """Keep the command."""
        self.rows.append((frame.stamp_s, frame.command.speed_mps, frame.command.yaw_rate_radps))


def drive(kind: FaultKind, *, seed: int = 0) -> tuple[Any, Commands, RunConfig]:
    config = apply_overrides(
        RunConfig(),
        {"camera.width_px": 188, "camera.height_px": 120, "sim.time_limit_s": 6.5},
    )
    fault = SensorFault(kind=kind, at_s=AT_S, duration_s=DURATION_S)
    config = dataclasses.replace(config, sensor=SensorConfig(faults=(fault,)))
    commands = Commands()
    metrics = run_episode("corridor", seed=seed, config=config, observer=commands)
    return metrics, commands, config


@pytest.mark.parametrize("kind", [FaultKind.BLACKOUT, FaultKind.FREEZE, FaultKind.DROP_BURST])
def test_blind_camera_stops_in_time_holds_and_resumes(kind: FaultKind) -> None:
    metrics, commands, config = drive(kind)
    assert not metrics.collided
    timeout_s = config.safety.lost_timeout_s
    moving_before = [s for t, s, _ in commands.rows if t < AT_S and s > 0.0]
    assert moving_before  # it drove before the fault
    stops = [t for t, s, _ in commands.rows if t >= AT_S and s == 0.0]
    assert stops
    first_stop_s = stops[0]
    # Stopped within the lost timeout of the fault's start (the last frame that saw anything
    # came before it) ...
    assert first_stop_s <= AT_S + timeout_s + 1e-9
    # ... and held still, without creeping or backing off blind, until the fault ended ...
    blind = [(s, w) for t, s, w in commands.rows if first_stop_s <= t < END_S]
    assert all(s == 0.0 for s, _ in blind)
    # ... then drove forward again within 2 s of the end (recovery: wait over, creep, hand back).
    assert any(s > 0.0 for t, s, _ in commands.rows if END_S <= t <= END_S + 2.0)


@pytest.mark.parametrize("kind", [FaultKind.OCCLUDE_LEFT, FaultKind.OCCLUDE_RIGHT])
def test_half_covered_camera_does_not_hit_a_wall(kind: FaultKind) -> None:
    metrics, _, _ = drive(kind)
    assert not metrics.collided
    assert metrics.min_clearance_m > 0.2


def test_same_seed_same_run() -> None:
    first = drive(FaultKind.FREEZE, seed=3)[1].rows
    again = drive(FaultKind.FREEZE, seed=3)[1].rows
    assert first == again


def test_a_covered_side_at_a_turn_is_not_taken_for_its_opening() -> None:
    # benchmarks/faults.py's one collision before the vanished-side rule: the L turn (a left
    # turn), seed 2, the right half covered from half-way (25.81 s) for 3 s. The covered side
    # read as an opening and the robot turned right into the corner; now the two right regions
    # that were valid one perceive step before count as vanished, the turn follows the
    # imbalance seen then (left), and the run reaches the goal.
    config = apply_overrides(RunConfig(), {"camera.width_px": 188, "camera.height_px": 120})
    fault = SensorFault(kind=FaultKind.OCCLUDE_RIGHT, at_s=25.81, duration_s=3.0)
    config = dataclasses.replace(config, sensor=SensorConfig(faults=(fault,)))
    metrics = run_episode("l-turn", seed=2, config=config, plots=False)
    assert metrics.outcome == "goal"
    assert metrics.min_clearance_m > 0.3
