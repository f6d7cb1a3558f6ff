"""The same recorded frames give the same commands in run's pipeline, replay, the combined core
and the three cores chained through their wire messages (the live ROS 1 / ROS 2 tests add the
nodes over the middleware: test_ros1_live.py, test_ros2_live.py)."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
import pytest

from taunav.pipeline import Pipeline
from taunav.ros.core import (
    CombinedCore,
    ControllerCore,
    OpticalFlowCore,
    TauCore,
    TauValuesData,
    array_to_image,
    flow_to_wire,
)
from taunav.types import FlowField

from .same_commands import (
    HEIGHT,
    RATE_HZ,
    RECORDINGS,
    WIDTH,
    Commands,
    Frames,
    after_first_flow,
    bag_frames,
    config,
    pipeline_commands,
    replay_commands,
)

if TYPE_CHECKING:
    from collections.abc import Callable
    from pathlib import Path

#: The creep of a recovery (recovery.creep_speed_mps), straight ahead.
CREEP = (0.12, 0.0)


@pytest.fixture(scope="module", params=list(RECORDINGS), ids=list(RECORDINGS))
def recorded(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return RECORDINGS[request.param](tmp_path_factory.mktemp("same"))


def chain_commands(
    frames: Frames, *, wire: Callable[[TauValuesData], TauValuesData] | None = None
) -> Commands:
    """The three cores chained through their messages: one command per TauValues."""
    run = config()
    flow, tau = OpticalFlowCore(config=run.perception), TauCore(config=run.tau)
    controller = ControllerCore(config=run.controller(), speed_mps=run.robot.speed_mps)
    commands = []
    for stamp_s, frame in frames:
        flow_msg = flow.on_image(array_to_image(frame, stamp_s=stamp_s, frame_id="front_camera"))
        taus_msg = None if flow_msg is None else tau.on_flow(flow_msg)
        if taus_msg is not None:
            twist = controller.on_taus(taus_msg if wire is None else wire(taus_msg))
            commands.append((twist.linear_x, twist.angular_z))
    return commands


def changes(commands: Commands) -> list[tuple[int, tuple[float, float]]]:
    """(frame, command) where the command changes: the story of a run in a few entries."""
    return [(k, c) for k, c in enumerate(commands) if k == 0 or c != commands[k - 1]]


def test_run_replay_combined_and_chain_give_the_same_commands(recorded: Path, tmp_path) -> None:
    frames = bag_frames(recorded)
    expected = pipeline_commands(frames)
    assert expected[0] == (0.0, 0.0)  # no flow yet: stop

    replayed = replay_commands(recorded, tmp_path / "replay")
    assert len(replayed) == len(frames)
    assert after_first_flow(replayed) == after_first_flow(expected)

    combined = CombinedCore(run_config=config())
    from_combined = []
    for stamp_s, frame in frames:
        image = array_to_image(frame, stamp_s=stamp_s, frame_id="front_camera")
        twist = combined.on_image(image).twist
        from_combined.append((twist.linear_x, twist.angular_z))
    assert after_first_flow(from_combined) == after_first_flow(expected)
    assert chain_commands(frames) == after_first_flow(expected)


def test_the_driving_recording_turns(tmp_path: Path) -> None:
    # the run turns: the comparison is not of straight lines only
    expected = pipeline_commands(bag_frames(RECORDINGS["driving"](tmp_path)))
    assert any(abs(yaw) > 0.05 for _, yaw in expected)


def test_a_robot_standing_still_is_seen_and_recovers_in_run_and_in_the_chain(
    tmp_path: Path,
) -> None:
    frames = bag_frames(RECORDINGS["standing still"](tmp_path))
    run = config()
    pipeline = Pipeline(run.pipeline())
    steps = [pipeline.step(frame, stamp_s) for stamp_s, frame in frames]
    # Every frame after the first is seen, and up to the creep (frame 61) all its features are
    # of zero flow (no tau); later, frame 73, noise lets a few far-left ones stand out.
    for k, step in enumerate(steps[1:], start=1):
        assert step.taus is not None
        assert step.taus.samples.n_seen > 0
        assert k > 61 or sum(step.taus.samples.counts) == 0
    expected = [(s.output.command.speed_mps, s.output.command.yaw_rate_radps) for s in steps]
    # Frame 0 has no flow (stop); the cycle starts at frame 1 and drives at 0.5 m/s into a lost
    # scene; lost for safety.lost_timeout_s = 1.5 s = 45 frames at 30 Hz: the stop at frame 46;
    # recovery.wait_s = 0.5 s = 15 frames later, frame 61, the camera seeing, it creeps.
    controller = run.controller()
    assert (controller.safety.lost_timeout_s, controller.recovery.wait_s) == (1.5, 0.5)
    assert controller.recovery.creep_speed_mps == CREEP[0]
    assert changes(expected) == [(0, (0.0, 0.0)), (1, (0.5, 0.0)), (46, (0.0, 0.0)), (61, CREEP)]
    assert chain_commands(frames) == after_first_flow(expected)
    # Without the features without a tau on the wire the controller node saw a blind camera
    # (n_seen = sum(counts) = 0) and held still where run creeps: the test sees the field.
    blind = chain_commands(frames, wire=lambda msg: replace(msg, unmeasured=0))
    assert after_first_flow(expected)[61 - 1] == CREEP  # the chain answers from frame 1 on
    assert blind[61 - 1] == (0.0, 0.0)
    assert blind != after_first_flow(expected)


def still_fields(n_features: int, frames: int) -> list[FlowField]:
    """Flow fields of ``n_features`` features, all of zero flow, at 30 Hz from 100 s."""
    rng = np.random.default_rng(0)
    x_px = rng.uniform(0.0, WIDTH - 1.0, n_features)
    y_px = rng.uniform(0.0, HEIGHT - 1.0, n_features)
    zeros = np.zeros(n_features)
    return [
        FlowField(width_px=WIDTH, height_px=HEIGHT, dt_s=1 / RATE_HZ, x_px=x_px, y_px=y_px,
                  vx_pxps=zeros, vy_pxps=zeros, stamp_s=100.0 + k / RATE_HZ)
        for k in range(frames)
    ]  # fmt: skip


@pytest.mark.parametrize("n_features", [40, 0], ids=["still view", "blind"])
def test_still_flow_is_not_blind_in_the_pipeline_nor_in_the_chain_stages(n_features: int) -> None:
    # The stages fed flow directly (no tracker): the pipeline's TauStage and ControlStage in
    # process, and the Tau and Controller cores through the wire, as the chain runs them.
    run = config()
    pipeline = Pipeline(run.pipeline())
    tau = TauCore(config=run.tau)
    controller = ControllerCore(config=run.controller(), speed_mps=run.robot.speed_mps)
    in_process, chained = [], []
    for field in still_fields(n_features, frames=75):
        command = pipeline.act(pipeline.tau_stage.update(field), field.stamp_s).command
        in_process.append((command.speed_mps, command.yaw_rate_radps))
        msg = tau.on_flow(flow_to_wire(field))
        assert msg is not None
        assert (sum(msg.counts), msg.unmeasured) == (0, n_features)  # zero flow: no tau
        twist = controller.on_taus(msg)
        chained.append((twist.linear_x, twist.angular_z))
    assert chained == in_process
    # Lost from frame 0 for 1.5 s: the stop at frame 45; after the 0.5 s wait (frame 60) a
    # camera that sees features creeps, a blind one (no feature at all) holds still.
    tail = [(60, CREEP)] if n_features else []
    assert changes(in_process) == [(0, (0.5, 0.0)), (45, (0.0, 0.0)), *tail]
