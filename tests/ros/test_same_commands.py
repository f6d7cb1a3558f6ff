"""The same recorded frames give the same commands in run's pipeline, replay, the combined core
and the three cores chained through their wire messages (the live ROS 1 / ROS 2 tests add the
nodes over the middleware: test_ros1_live.py, test_ros2_live.py)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

from taunav.ros.core import (
    CombinedCore,
    ControllerCore,
    OpticalFlowCore,
    TauCore,
    array_to_image,
)

from .same_commands import (
    after_first_flow,
    bag_frames,
    config,
    pipeline_commands,
    record_bag,
    replay_commands,
)

if TYPE_CHECKING:
    from pathlib import Path


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return record_bag(tmp_path_factory.mktemp("same"))


def test_run_replay_combined_and_chain_give_the_same_commands(recorded: Path, tmp_path) -> None:
    frames = bag_frames(recorded)
    expected = pipeline_commands(frames)
    # the run turns: the comparison is not of straight lines only
    assert any(abs(yaw) > 0.05 for _, yaw in expected)
    assert expected[0] == (0.0, 0.0)  # no flow yet: stop

    replayed = replay_commands(recorded, tmp_path / "replay")
    assert len(replayed) == len(frames)
    assert after_first_flow(replayed) == after_first_flow(expected)

    run = config()
    combined = CombinedCore(run_config=run)
    flow, tau = OpticalFlowCore(config=run.perception), TauCore(config=run.tau)
    controller = ControllerCore(config=run.controller(), speed_mps=run.robot.speed_mps)
    from_combined, from_chain = [], []
    for stamp_s, frame in frames:
        image = array_to_image(frame, stamp_s=stamp_s, frame_id="front_camera")
        twist = combined.on_image(image).twist
        from_combined.append((twist.linear_x, twist.angular_z))
        flow_msg = flow.on_image(image)
        taus_msg = None if flow_msg is None else tau.on_flow(flow_msg)
        if taus_msg is not None:
            chained = controller.on_taus(taus_msg)
            from_chain.append((chained.linear_x, chained.angular_z))
    assert after_first_flow(from_combined) == after_first_flow(expected)
    assert from_chain == after_first_flow(expected)
