"""Live ROS 2 tests of perception.derotation = imu: the yaw rate over rclpy / Fast DDS.

The combined and tau nodes subscribe to sensor_msgs/Imu (or nav_msgs/Odometry) only while
derotation is imu, derotate each frame with the samples that came with it, and say when none
came; the simulator node publishes its gyro, so the loop closes without Gazebo.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest

from taunav.config import RunConfig, apply_overrides
from taunav.ros.core import TOPICS, CombinedCore
from taunav.ros.ros2.messages import (
    camera_info_msg,
    image_from_msg,
    image_to_msg,
    imu_msg,
    stamp_of,
    taus_from_msg,
)
from taunav.ros.ros2.nodes import CombinedNode, TauNode
from taunav.ros.ros2.sim_node import SimNode
from taunav.ros.sim_core import SIM_TOPICS
from taunav.sim import CameraConfig, make
from taunav.sim.camera import camera_intrinsics
from tests.ros.ros2_support import HEIGHT, LOW_RES, RATE_HZ, WIDTH, wait_until
from tests.ros.test_ros2_live import Graph

if TYPE_CHECKING:
    from collections.abc import Iterator

    from taunav.ros.core import TauValuesData

pytestmark = [pytest.mark.ros2, pytest.mark.filterwarnings("ignore:TauStage:UserWarning")]

DEROTATE = {"perception.derotation": "imu", "ros.publish_taus": True}


@pytest.fixture
def graph(ros2: Any, ros2_context: Any) -> Iterator[Graph]:
    g = Graph(ros2, ros2_context)
    yield g
    g.close()


def turning_frames(ros: Any, count: int) -> tuple[list[Any], list[Any], Any]:
    """Images and Imu messages of a drive up the corridor turning left at 0.6 rad/s, and the
    CameraInfo of the camera (its focal length is what derotation needs)."""
    env = make("corridor", camera=CameraConfig(width_px=WIDTH, height_px=HEIGHT, rate_hz=RATE_HZ))
    obs, info = env.reset(seed=0)
    images, imus = [], []
    for _ in range(count):
        stamp_s = 100.0 + float(info["stamp_s"])
        images.append(image_to_msg(ros, _image(obs, stamp_s)))
        imus.append(imu_msg(ros, stamp_s=stamp_s, yaw_rate_radps=info["true_yaw_rate_radps"],
                            noise_radps=0.0, frame_id="base_link"))  # fmt: skip
        obs, _, _, info = env.step((0.3, 0.6))
    k = camera_intrinsics(env.camera)
    info_msg = camera_info_msg(ros, stamp_s=100.0, frame_id="front_camera", width=k.width,
                               height=k.height, fx=k.fx, fy=k.fy, cx=k.cx, cy=k.cy)  # fmt: skip
    return images, imus, info_msg


def _image(obs: Any, stamp_s: float) -> Any:
    from taunav.ros.core import array_to_image  # noqa: PLC0415

    return array_to_image(obs, stamp_s=stamp_s, frame_id="front_camera")


def _region_taus(data: TauValuesData) -> tuple[float, ...]:
    """The per-frame region taus at wire precision (TauValues carries float32)."""
    values = (data.tau_fl, data.tau_l, data.tau_c, data.tau_r, data.tau_fr)
    return tuple(float(np.float32(v)) for v in values)


def test_the_combined_node_derotates_with_the_imu_and_says_when_it_is_missing(
    graph: Graph,
) -> None:
    ros = graph.ros
    node = graph.start(CombinedNode, parameter_overrides=DEROTATE)
    probe = graph.probe
    taus = probe.listen(TOPICS["taus"], ros.TauValues)
    imu_pub = probe.publisher(TOPICS["imu"], ros.Imu)
    info_pub = probe.publisher(TOPICS["camera_info"], ros.CameraInfo)
    image_pub = probe.publisher(TOPICS["image"], ros.Image)
    probe.wait_connected()
    # Subscribed to the IMU (the default source), not to odometry.
    assert probe.node.count_subscribers(TOPICS["imu"]) == 1
    assert probe.node.count_subscribers(TOPICS["odom"]) == 0
    images, imus, info = turning_frames(ros, 10)
    info_pub.publish(info)
    wait_until(lambda: node.core.intrinsics is not None, timeout_s=5.0, what="the CameraInfo")
    # Lock-step: each frame's Imu, then the frame once the node has the sample; the next once
    # the node has handled the frame.
    for k, (image, imu) in enumerate(zip(images, imus, strict=True)):
        imu_pub.publish(imu)
        wait_until(lambda n=k: node.core.yaw_rate_samples > n, timeout_s=5.0, what=f"Imu {k}")
        image_pub.publish(image)
        wait_until(lambda n=k: sum(node.core.yaw_rate_stats.values()) > n, timeout_s=10.0,
                   what=f"frame {k}")  # fmt: skip
    wait_until(lambda: len(taus) == 9, timeout_s=5.0, what="9 TauValues")
    stats = node.core.yaw_rate_stats
    assert stats["measured"] == 9  # every frame after the first had its sample
    assert not [s for s in graph.logs("combined") if "yaw-rate" in s]

    # Pin: the node adds nothing: a core fed the same samples and frames publishes the same
    # taus; one without derotation other taus (the turn is in the flow).
    run = apply_overrides(RunConfig(), {"perception.derotation": "imu"})
    same, plain = CombinedCore(run_config=run), CombinedCore()
    for core in (same, plain):
        core.on_camera_info(height=info.height, width=info.width, k=list(info.k), d=[])
    want, without = [], []
    for image, imu in zip(images, imus, strict=True):
        same.on_yaw_rate(stamp_of(imu), imu.angular_velocity.z)
        out, ref = same.on_image(image_from_msg(image)), plain.on_image(image_from_msg(image))
        if out.taus is not None:
            want.append(_region_taus(out.taus))
        if ref.taus is not None:
            without.append(_region_taus(ref.taus))
    got = [_region_taus(taus_from_msg(m)) for m in taus.snapshot()]
    assert len(got) == len(want) == len(without) == 9
    assert got == want
    assert got != without

    # The IMU goes quiet: the next frames come without a sample; the node warns once and
    # keeps commanding (finite).
    more, _, _ = turning_frames(ros, 14)
    cmds = probe.listen(TOPICS["cmd_vel"], ros.Twist)
    wait_until(lambda: cmds.subscription.get_publisher_count() > 0, timeout_s=10.0,
               what="the cmd_vel publisher")  # fmt: skip
    for k, image in enumerate(more[10:]):
        image.header.stamp.sec += 1  # 1 s later: the last sample is stale
        image_pub.publish(image)
        wait_until(lambda n=k: sum(node.core.yaw_rate_stats.values()) > 10 + n,
                   timeout_s=10.0, what=f"frame {10 + k}")  # fmt: skip
    wait_until(lambda: any("older than the frame" in s for s in graph.logs("combined")),
               timeout_s=5.0, what="the warning about the stale yaw rate")  # fmt: skip
    assert node.core.yaw_rate_stats["stale"] == 4
    assert all(math.isfinite(c.linear.x) and math.isfinite(c.angular.z) for c in cmds.snapshot())


def test_without_samples_the_node_reports_them_missing_and_switching_unsubscribes(
    graph: Graph,
) -> None:
    ros = graph.ros
    node = graph.start(CombinedNode, parameter_overrides=DEROTATE)
    tau = graph.start(TauNode, parameter_overrides={"perception.derotation": "imu",
                                                    "ros.yaw_rate_source": "odom"})  # fmt: skip
    probe = graph.probe
    image_pub = probe.publisher(TOPICS["image"], ros.Image)
    probe.wait_connected()
    # The tau node reads odometry: it subscribes to /odom.
    wait_until(lambda: probe.node.count_subscribers(TOPICS["odom"]) == 1, timeout_s=5.0,
               what="the tau node's odometry subscription")  # fmt: skip
    images, _, _ = turning_frames(ros, 4)
    for k, image in enumerate(images):
        image_pub.publish(image)
        wait_until(lambda n=k: sum(node.core.yaw_rate_stats.values()) > n, timeout_s=10.0,
                   what=f"frame {k}")  # fmt: skip
    wait_until(lambda: any("no yaw-rate sample has arrived on /imu/data" in s
                           for s in graph.logs("combined")),
               timeout_s=5.0, what="the warning about the missing IMU")  # fmt: skip
    assert node.core.yaw_rate_stats["missing"] == 4
    assert tau.core.yaw_rate_source.startswith("/odom")

    # derotation back to none: the subscription goes.
    [ok] = probe.set_parameters("combined", {"perception.derotation": "none"})
    assert ok.successful
    wait_until(lambda: probe.node.count_subscribers(TOPICS["imu"]) == 0, timeout_s=5.0,
               what="the IMU subscription to go")  # fmt: skip
    [ok] = probe.set_parameters("combined", {"perception.derotation": "imu"})
    assert ok.successful
    wait_until(lambda: probe.node.count_subscribers(TOPICS["imu"]) == 1, timeout_s=5.0,
               what="the IMU subscription to come back")  # fmt: skip


def test_the_sim_node_publishes_its_gyro_and_closes_the_loop_with_derotation(
    graph: Graph,
) -> None:
    ros = graph.ros
    imus = graph.probe.listen(SIM_TOPICS["imu"], ros.Imu)
    sim = graph.start(
        SimNode, parameter_overrides={**LOW_RES, "sim.time_limit_s": 2.0, "lockstep": True}
    )
    node = graph.start(CombinedNode, parameter_overrides={"perception.derotation": "imu"})
    wait_until(lambda: sim.status().done, timeout_s=120.0, what="the end of the episode")
    status = sim.status()
    assert status.frames == 61
    assert not status.collided
    wait_until(lambda: len(imus) >= 61, timeout_s=5.0, what="61 Imu messages")
    got = imus.snapshot()
    assert got[0].header.frame_id == "base_link"
    assert got[0].orientation_covariance[0] == -1.0
    # The simulator's gyro: the default Jackal noise (its variance on z) and bias.
    run = RunConfig()
    assert got[0].angular_velocity_covariance[8] == pytest.approx(run.sensor.gyro_noise_radps**2)
    stats = node.core.yaw_rate_stats
    # Each frame had its sample (the sim publishes the Imu before the image); the first
    # frame has no previous one to average from and takes the latest sample. The sim starts
    # once the images are subscribed: the IMU's subscription may match a frame or two later.
    assert stats["measured"] >= 55
    assert stats["missing"] <= 3
    assert stats["stale"] == 0
    assert status.travelled_m > 0.3  # it drove
