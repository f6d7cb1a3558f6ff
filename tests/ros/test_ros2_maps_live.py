"""The ROS 2 maps node over real rclpy / Fast DDS: OpticalFlow in, two rgb8 images out.

A probe node publishes OpticalFlow messages and listens to ``/taunav/keypoint_map`` and
``/taunav/flow_histogram``; nothing is faked. Also the parameter tables of both adapters.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest
import yaml

from taunav.ros.core import TOPICS, OpticalFlowData
from taunav.ros.nodes.maps import maps_specs
from taunav.ros.ros1 import parameters as ros1
from taunav.ros.ros1.runtime import NODE_NAMES, Node
from taunav.ros.ros2 import parameters as ros2
from taunav.ros.ros2.messages import flow_to_msg, stamp_of
from tests.ros.ros2_support import Probe, Spinner, wait_until

if TYPE_CHECKING:
    from collections.abc import Iterator

W, H = 188, 120
ROOT = Path(__file__).resolve().parents[2]
ROS1_FILE = ROOT / "ros1" / "taunav_ros1" / "config" / "defaults.yaml"
ROS2_FILE = ROOT / "ros2" / "taunav_ros" / "config" / "taunav.yaml"


def test_both_adapters_take_the_maps_parameters_and_their_files_agree() -> None:
    one = {s.name: (s.default, s.description) for s in ros1.node_specs(Node.MAPS)}
    two = {s.name: (s.default, s.description) for s in ros2.node_specs(ros2.MAPS_NODE_NAME)}
    assert one == two == {s.name: (s.default, s.description) for s in maps_specs()}
    assert ros1.param_name("maps.period_s") == "~maps/period_s"

    def leaves(tree: dict[str, Any], prefix: str = "") -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in tree.items():
            out.update(leaves(value, f"{prefix}{key}.") if isinstance(value, dict) else
                       {f"{prefix}{key}": value})  # fmt: skip
        return out

    first = yaml.safe_load(ROS1_FILE.read_text(encoding="utf-8"))[NODE_NAMES[Node.MAPS]]
    second = yaml.safe_load(ROS2_FILE.read_text(encoding="utf-8"))["/**/maps"]["ros__parameters"]
    assert leaves(first) == leaves(second) == {k: v[0] for k, v in one.items()}


def flow_msg(ros: Any, stamp_s: float, *, x_px: float, speed_pxps: float) -> Any:
    """40 features in a column at ``x_px``, all moving right at ``speed_pxps``."""
    y = np.linspace(10.0, H - 10.0, 40, dtype=np.float32)
    x = np.full_like(y, x_px)
    data = OpticalFlowData(stamp_s=stamp_s, frame_id="front_camera", height=H, width=W,
                           dt=1 / 30, x=x, y=y, vx=np.full_like(y, speed_pxps),
                           vy=np.zeros_like(y))  # fmt: skip
    return flow_to_msg(ros, data)


@pytest.fixture
def probe(ros2: Any, ros2_context: Any) -> Iterator[tuple[Probe, Any, Spinner]]:
    from taunav.ros.ros2.maps_node import MapsNode  # noqa: PLC0415

    node = MapsNode(ros2, context=ros2_context,
                    parameter_overrides={"maps.period_s": 0.2, "maps.width_px": 320})  # fmt: skip
    probe = Probe(ros2, ros2_context)
    spinner = Spinner(ros2, ros2_context, [probe.node, node.node])
    yield probe, node, spinner
    spinner.stop()
    node.destroy()
    probe.node.destroy_node()


@pytest.mark.ros2
def test_the_maps_node_publishes_both_images_and_they_follow_the_flow(
    ros2: Any, probe: tuple[Probe, Any, Spinner]
) -> None:
    prob, node, _ = probe
    keypoints = prob.listen(TOPICS["keypoint_map"], ros2.Image)
    histogram = prob.listen(TOPICS["flow_histogram"], ros2.Image)
    flow = prob.publisher(TOPICS["flow"], ros2.OpticalFlow)
    prob.wait_connected()

    def received_after(stamp_s: float) -> tuple[Any, Any]:
        def done() -> bool:
            return all(any(abs(stamp_of(m) - stamp_s) < 1e-6 for m in box.snapshot())
                       for box in (keypoints, histogram))  # fmt: skip

        wait_until(done, timeout_s=20.0, what=f"the maps of the flow stamped {stamp_s}")
        return tuple(next(m for m in box.snapshot() if abs(stamp_of(m) - stamp_s) < 1e-6)
                     for box in (keypoints, histogram))  # fmt: skip

    flow.publish(flow_msg(ros2, 10.0, x_px=30.0, speed_pxps=2.0))
    first = received_after(10.0)
    # Ten seconds later (past the 5 s window): features on the right, 100x faster.
    flow.publish(flow_msg(ros2, 20.0, x_px=160.0, speed_pxps=200.0))
    second = received_after(20.0)
    for msg in (*first, *second):
        assert (msg.encoding, msg.width, msg.step) == ("rgb8", 320, 960)
        assert len(msg.data) == msg.height * msg.step
        assert msg.header.frame_id == "front_camera"
    assert first[0].height == second[0].height  # the same figure, the same size
    for before, after in zip(first, second, strict=True):
        assert bytes(before.data) != bytes(after.data)
    assert node.core.maps().frames == 1  # the window dropped the first field

    # A parameter change at run time: a bad one is refused with the reason, a good one used.
    results = prob.set_parameters("maps", {"maps.period_s": 0.01})
    assert not results[0].successful
    assert "maps.period_s" in results[0].reason
    assert prob.set_parameters("maps", {"maps.width_px": 400})[0].successful
    flow.publish(flow_msg(ros2, 21.0, x_px=100.0, speed_pxps=20.0))
    third = received_after(21.0)
    assert [m.width for m in third] == [400, 400]
