"""Episode bags (taunav.io.bags.samples): ROS 2 MCAP and ROS 1 round trips, messages, atomicity."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rosbags.highlevel import AnyReader

from taunav import Command, InputError
from taunav.io.bags import (
    BagFormat,
    BagSample,
    BagTopics,
    BagWriter,
    bag_image_topics,
    iter_bag_images,
    write_ros1_bag,
    write_ros2_bag,
)

from .support import H, W, samples

if TYPE_CHECKING:
    from pathlib import Path


def test_round_trip_pixels_and_stamps(written: Path) -> None:
    expected = samples()
    got = list(iter_bag_images(written))
    assert len(got) == len(expected)
    for (stamp_s, frame), sample in zip(got, expected, strict=True):
        assert frame.dtype == np.uint8
        assert frame.shape == (H, W)
        np.testing.assert_array_equal(frame, sample.image)
        assert stamp_s == pytest.approx(sample.stamp_s, abs=1e-9)  # nanosecond resolution


def test_topics_and_only_image_topics_listed(written: Path) -> None:
    assert bag_image_topics(written) == ["/front/image_raw"]
    with AnyReader([written]) as reader:
        assert sorted(c.topic for c in reader.connections) == [
            "/front/image_raw",
            "/jackal_velocity_controller/cmd_vel",
            "/odom",
        ]


def test_odometry_and_twist_content(written: Path) -> None:
    expected = samples()
    with AnyReader([written]) as reader:
        odom = [
            reader.deserialize(raw, c.msgtype)
            for c, _, raw in reader.messages()
            if c.topic == "/odom"
        ]
        twists = [
            (t, reader.deserialize(raw, c.msgtype))
            for c, t, raw in reader.messages()
            if c.topic == "/jackal_velocity_controller/cmd_vel"
        ]
    assert len(odom) == 5
    for message, sample in zip(odom, expected, strict=True):
        assert message.header.frame_id == "odom"
        assert message.child_frame_id == "base_link"
        assert message.pose.pose.position.x == pytest.approx(sample.pose.x_m)
        assert message.pose.pose.position.y == pytest.approx(sample.pose.y_m)
        q = message.pose.pose.orientation
        # Yaw-only quaternion (0, 0, sin(theta/2), cos(theta/2)): theta = 2 atan2(z, w).
        assert (q.x, q.y) == (0.0, 0.0)
        assert 2.0 * math.atan2(q.z, q.w) == pytest.approx(sample.pose.theta_rad)
    # The last sample has no command: four twists, stamped like their frames.
    assert len(twists) == 4
    for (stamp_ns, twist), sample in zip(twists, expected, strict=False):
        assert stamp_ns == round(sample.stamp_s * 1e9)
        assert twist.linear.x == pytest.approx(0.5)
        assert twist.angular.z == pytest.approx(sample.command.yaw_rate_radps)


def test_image_header(written: Path) -> None:
    with AnyReader([written]) as reader:
        c, _, raw = next(reader.messages())
        message = reader.deserialize(raw, c.msgtype)
    assert c.topic == "/front/image_raw"
    assert message.encoding == "mono8"
    assert message.header.frame_id == "front_camera"
    assert (message.height, message.width, message.step) == (H, W, W)


def test_exists_needs_overwrite(tmp_path: Path) -> None:
    path = tmp_path / "episode.bag"
    write_ros1_bag(path, samples(2))
    with pytest.raises(InputError, match="exists already"):
        write_ros1_bag(path, samples(3))
    assert write_ros1_bag(path, samples(3), overwrite=True) == 3
    assert len(list(iter_bag_images(path))) == 3
    folder = tmp_path / "episode"
    write_ros2_bag(folder, samples(2))
    write_ros2_bag(folder, samples(4), overwrite=True)
    assert len(list(iter_bag_images(folder))) == 4


@pytest.mark.parametrize("name", ["episode.bag", "episode", "episode.mcap"])
def test_failed_write_leaves_nothing(tmp_path: Path, name: str) -> None:
    path = tmp_path / name

    def record() -> None:
        with BagWriter(path) as writer:
            for sample in samples(2):
                writer.write(sample)
            msg = "simulated crash"
            raise RuntimeError(msg)

    with pytest.raises(RuntimeError, match="simulated crash"):
        record()
    assert list(tmp_path.iterdir()) == []  # no bag and no temporary files


def test_decreasing_stamps_rejected(tmp_path: Path) -> None:
    first, second = samples(2)
    with pytest.raises(InputError, match="non-decreasing"):
        write_ros2_bag(tmp_path / "b", [second, first])
    assert list(tmp_path.iterdir()) == []


def test_custom_topics(tmp_path: Path) -> None:
    topics = BagTopics(image="/cam/image", odom="/gt", cmd_vel="/cmd", camera_frame="cam")
    path = tmp_path / "b.bag"
    write_ros1_bag(path, samples(2), topics=topics)
    assert bag_image_topics(path) == ["/cam/image"]
    assert len(list(iter_bag_images(path))) == 2  # the only image topic is chosen


def test_format_checks(tmp_path: Path) -> None:
    assert BagFormat.from_path("x.bag") is BagFormat.ROS1
    assert BagFormat.from_path("x.mcap") is BagFormat.ROS2_MCAP
    assert BagFormat.from_path("folder") is BagFormat.ROS2_MCAP
    with pytest.raises(InputError, match=r"must be a file ending in \.bag"):
        BagWriter(tmp_path / "x.mcap", bag_format=BagFormat.ROS1)
    with pytest.raises(InputError, match="starting with '/'"):
        BagTopics(image="front")


def test_sample_validation() -> None:
    image = np.zeros((2, 3), dtype=np.uint8)
    with pytest.raises(InputError, match=r"BagSample\.image: expected a non-empty uint8"):
        BagSample(0.0, np.zeros((2, 3), dtype=np.float32))
    with pytest.raises(InputError, match=r"BagSample\.image"):
        BagSample(0.0, np.zeros((2, 3, 3), dtype=np.uint8))
    with pytest.raises(InputError, match=r"BagSample\.stamp_s"):
        BagSample(-1.0, image)
    with pytest.raises(InputError, match=r"BagSample\.stamp_s"):
        BagSample(math.nan, image)
    sample = BagSample(1, image, command=(0.5, 0.0))
    assert sample.command == Command(0.5, 0.0)
    assert not sample.image.flags.writeable  # a frozen copy


@settings(max_examples=15, deadline=None)
@given(
    height=st.integers(1, 9),
    width=st.integers(1, 9),
    stamps=st.lists(st.integers(0, 10**12), min_size=1, max_size=4).map(sorted),
    seed=st.integers(0, 2**32 - 1),
)
def test_round_trip_property(tmp_path_factory, height, width, stamps, seed) -> None:
    # Any frame size and any whole-nanosecond stamps come back exactly from both bag kinds.
    rng = np.random.default_rng(seed)
    frames = [rng.integers(0, 256, (height, width), dtype=np.uint8) for _ in stamps]
    batch = [BagSample(ns / 1e9, f) for ns, f in zip(stamps, frames, strict=True)]
    folder = tmp_path_factory.mktemp("prop")
    for path, write in ((folder / "a.bag", write_ros1_bag), (folder / "a.mcap", write_ros2_bag)):
        write(path, batch)
        got = list(iter_bag_images(path))
        assert [round(s * 1e9) for s, _ in got] == stamps
        for (_, frame), want in zip(got, frames, strict=True):
            np.testing.assert_array_equal(frame, want)
