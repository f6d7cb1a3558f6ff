"""NavEnv.step's sub-step clearance shortcut against an exact footprint check at every step.

Between two frames the robot moves in n = ceil(physics_hz / rate_hz) physics steps, and
`NavEnv.step` skips the exact footprint clearance at a step before the frame's last when a
rigid-motion lower bound (the last exact clearance minus how far any footprint point can have
moved since) proves that step can neither touch a surface nor lower the episode's minimum
clearance. Here a reference integrates the same commands with `step_robot` and computes the
exact clearance at *every* physics step, independently of the environment's bookkeeping, and
both must agree at every frame: pose, collision (and the frame it happens at), goal, the
frame's clearance and the episode's minimum clearance.

The tolerance is zero: the shortcut only decides *whether* to call the exact clearance at a
step, and both sides evaluate the same function at the same poses, so any difference (even
1e-15 m) means a skipped step mattered: a bound that is wrong. The last test breaks the bound
on purpose and sees the comparison fail, so the check is not a tautology.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest

from taunav.experiments.episode import run_config, run_episode
from taunav.sim.camera import CameraConfig
from taunav.sim.env import NavEnv
from taunav.sim.geometry import CONTACT_TOLERANCE_M, footprint_clearance_m, obstacles_from_world
from taunav.sim.robot import RobotConfig, RobotState, step_robot
from taunav.sim.world import load_world
from taunav.types import Command, Pose2D

if TYPE_CHECKING:
    from taunav.sim.ground_truth import GroundTruth
    from taunav.sim.world import World


class _BlankRenderer:
    """A 4x2 gray frame at any pose: the physics is under test, not the picture."""

    def render(self, pose: Pose2D) -> np.ndarray[Any, np.dtype[np.uint8]]:
        del pose
        return np.full((2, 4), 128, dtype=np.uint8)

    def ground_truth(self, pose: Pose2D) -> GroundTruth:
        raise NotImplementedError(pose)


@dataclass(frozen=True)
class _Frame:
    pose: Pose2D
    collided: bool
    goal_reached: bool
    clearance_m: float
    episode_min_clearance_m: float
    physics_steps: int


def _env(world: World, *, rate_hz: float, physics_hz: float, robot: RobotConfig) -> NavEnv:
    camera = CameraConfig(width_px=4, height_px=2, rate_hz=rate_hz)
    return NavEnv(world, camera=camera, robot=robot, physics_hz=physics_hz,
                  renderer=_BlankRenderer())  # fmt: skip


def _with_shortcut(env: NavEnv, commands: list[Command], *, seed: int) -> list[_Frame]:
    _, info = env.reset(seed=seed)
    frames = [_frame(info)]
    for command in commands:
        if env.done:
            break
        _, _, _, info = env.step(command, render=False)
        frames.append(_frame(info))
    return frames


def _frame(info: dict[str, Any]) -> _Frame:
    return _Frame(info["pose"], info["collided"], info["goal_reached"], info["min_clearance_m"],
                  info["episode_min_clearance_m"], info["physics_steps"])  # fmt: skip


def _exact(
    world: World, start: Pose2D, commands: list[Command], *, rate_hz: float, physics_hz: float,
    robot: RobotConfig, time_limit_s: float,
) -> list[_Frame]:  # fmt: skip
    """The same episode with the exact footprint clearance at every physics step."""
    obstacles = obstacles_from_world(world)
    goal = world.goal

    def clearance(pose: Pose2D) -> float:
        return footprint_clearance_m(obstacles, pose, length_m=robot.length_m,
                                     width_m=robot.width_m)  # fmt: skip

    def in_goal(pose: Pose2D) -> bool:
        return goal is not None and math.hypot(pose.x_m - goal.x_m,
                                               pose.y_m - goal.y_m) <= goal.radius_m  # fmt: skip

    substeps = max(1, math.ceil(physics_hz / rate_hz - 1e-9))
    max_frames = max(1, math.ceil(time_limit_s * rate_hz - 1e-9))
    dt_s = 1.0 / (rate_hz * substeps)
    state = RobotState(pose=start)
    lowest = clearance(start)
    collided, reached = False, in_goal(start)
    frames = [_Frame(start, collided, reached, lowest, lowest, 0)]
    for index, command in enumerate(commands):
        if collided or reached or index >= max_frames:
            break
        steps = 0
        for _ in range(substeps):
            state = step_robot(state, command, dt_s, config=robot)
            steps += 1
            reached = in_goal(state.pose)
            now = clearance(state.pose)
            lowest = min(lowest, now)
            collided = now <= CONTACT_TOLERANCE_M
            if collided or reached:
                break
        frames.append(_Frame(state.pose, collided, reached, now, lowest, steps))
    return frames


def _random_commands(rng: np.random.Generator, robot: RobotConfig, frames: int) -> list[Command]:
    """A wandering robot: speed and turn rate redrawn every few frames, often at the limits."""
    commands: list[Command] = []
    while len(commands) < frames:
        speed = float(rng.choice([robot.max_speed_mps, rng.uniform(-0.3, robot.max_speed_mps)]))
        turn = float(rng.uniform(-1.0, 1.0)) * robot.max_yaw_rate_radps
        commands += [Command(speed, turn)] * int(rng.integers(1, 30))
    return commands[:frames]


def _compare(world_id: str, seed: int, *, rate_hz: float, physics_hz: float) -> list[_Frame]:
    world = load_world(world_id)
    robot = RobotConfig()
    env = _env(world, rate_hz=rate_hz, physics_hz=physics_hz, robot=robot)
    commands = _random_commands(np.random.default_rng(seed), robot, frames=int(60 * rate_hz))
    ours = _with_shortcut(env, commands, seed=seed)
    reference = _exact(world, ours[0].pose, commands, rate_hz=rate_hz, physics_hz=physics_hz,
                       robot=robot, time_limit_s=world.time_limit_s)  # fmt: skip
    assert len(ours) == len(reference)
    for index, (got, want) in enumerate(zip(ours, reference, strict=True)):
        assert got == want, f"{world_id} seed {seed}, frame {index}: {got} != exact {want}"
    return ours


# Worlds with walls (corridor), a box (central-obstacle) and pillars (avenue, complex); 10 Hz
# frames at 100 Hz physics are 10 steps a frame, 9 of which the shortcut may skip; 1 kHz
# physics at 10 Hz is 100 a frame (slow: 25 s).
CASES = [(world, seed) for world in ("corridor", "central-obstacle", "avenue", "complex")
         for seed in range(4)]  # fmt: skip


@pytest.mark.parametrize(
    ("rate_hz", "physics_hz"),
    [(30.0, 100.0), (10.0, 100.0), pytest.param(10.0, 1000.0, marks=pytest.mark.slow)],
)
def test_random_motions_near_walls_match_the_exact_check(rate_hz: float, physics_hz: float) -> None:
    outcomes = [_compare(w, s, rate_hz=rate_hz, physics_hz=physics_hz)[-1] for w, s in CASES]
    # The wandering robot does meet the walls: the comparison covered contacts and close calls.
    assert sum(f.collided for f in outcomes) >= len(CASES) // 2
    assert min(f.episode_min_clearance_m for f in outcomes) <= CONTACT_TOLERANCE_M


class _Commands:
    """Observer of a run: the command sent for each frame (the last one is never applied)."""

    def __init__(self) -> None:
        self.commands: list[Command] = []
        self.poses: list[Pose2D] = []

    def start(self, **_: Any) -> None:
        pass

    def frame(self, frame: Any) -> None:
        self.commands.append(frame.command)
        self.poses.append(frame.pose)


@pytest.mark.parametrize(
    "world_id", ["central-obstacle", pytest.param("complex", marks=pytest.mark.slow)]
)
def test_closed_loop_episode_matches_the_exact_check(world_id: str) -> None:
    # The commands of a real closed-loop episode (the pipeline driving past a box, between
    # pillars), replayed with the shortcut and with the exact check.
    config = run_config({"camera.width_px": 188, "camera.height_px": 120,
                         "camera.rate_hz": 30.0})  # fmt: skip
    observer = _Commands()
    metrics = run_episode(world_id, seed=0, config=config, observer=observer)
    world = load_world(world_id)
    rate_hz, physics_hz = config.camera.rate_hz, config.sim.physics_hz
    commands = observer.commands[:-1]
    env = _env(world, rate_hz=rate_hz, physics_hz=physics_hz, robot=config.robot)
    ours = _with_shortcut(env, commands, seed=0)
    assert [f.pose for f in ours] == observer.poses  # the replay is that episode
    reference = _exact(world, ours[0].pose, commands, rate_hz=rate_hz, physics_hz=physics_hz,
                       robot=config.robot, time_limit_s=world.time_limit_s)  # fmt: skip
    assert ours == reference
    assert reference[-1].goal_reached == metrics.goal_reached
    assert reference[-1].collided == metrics.collided


def test_a_wrong_bound_is_caught(monkeypatch: pytest.MonkeyPatch) -> None:
    # A bound that ignores the motion (no footprint point moves) skips steps that matter: the
    # exact reference then disagrees somewhere, so the comparison above can fail.
    monkeypatch.setattr(NavEnv, "_max_shift_m", lambda self, before, after: 0.0)
    failures = 0
    for world_id, seed in CASES:
        try:
            _compare(world_id, seed, rate_hz=10.0, physics_hz=100.0)
        except AssertionError:
            failures += 1
    assert failures > 0
