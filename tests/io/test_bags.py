"""ROS bags (taunav.io.bags): ROS 2 MCAP and ROS 1 round trips, encodings, errors, atomicity."""

from __future__ import annotations

import math
import sqlite3
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rosbags.highlevel import AnyReader
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

import taunav
from taunav import Command, InputError
from taunav.io.bags import (
    BagFormat,
    BagSample,
    BagTopics,
    BagWriter,
    MessageBagWriter,
    bag_image_topics,
    iter_bag_images,
    typestore_for,
    write_ros1_bag,
    write_ros2_bag,
)
from taunav.sim.world import Pose2D

H, W = 24, 32


def samples(count: int = 5) -> list[BagSample]:
    rng = np.random.default_rng(7)
    # Stamps k * 0.05 s are whole nanoseconds, so they survive the bag's integer nanoseconds.
    return [
        BagSample(
            stamp_s=0.05 * k,
            image=rng.integers(0, 256, (H, W), dtype=np.uint8),
            pose=Pose2D(0.1 * k, -0.2 * k, 0.3 * k - 1.0),
            command=Command(0.5, 0.1 * k) if k < count - 1 else None,
        )
        for k in range(count)
    ]


WRITERS = {
    "ros2-dir": (write_ros2_bag, "episode"),
    "ros2-mcap": (write_ros2_bag, "episode.mcap"),
    "ros1": (write_ros1_bag, "episode.bag"),
}


@pytest.fixture(params=sorted(WRITERS))
def written(request, tmp_path: Path) -> Path:
    write, name = WRITERS[request.param]
    path = tmp_path / name
    assert write(path, samples()) == 5
    return path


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


def test_missing_topic_lists_image_topics(written: Path) -> None:
    with pytest.raises(InputError, match=r"no image topic '/camera'.*/front/image_raw"):
        iter_bag_images(written, topic="/camera")


@pytest.mark.parametrize("name", ["episode.bag", "episode.mcap"])
@pytest.mark.parametrize("fraction", [0.2, 0.8])
def test_truncated_file(tmp_path: Path, name: str, fraction: float) -> None:
    write = write_ros1_bag if name.endswith(".bag") else write_ros2_bag
    path = tmp_path / name
    write(path, samples())
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * fraction)])
    with pytest.raises(InputError, match=r"cannot read the bag \(truncated or corrupt\?\)"):
        list(iter_bag_images(path))


def test_truncated_storage_in_rosbag2_folder(tmp_path: Path) -> None:
    path = tmp_path / "episode"
    write_ros2_bag(path, samples())
    storage = path / "episode.mcap"
    storage.write_bytes(storage.read_bytes()[:300])
    with pytest.raises(InputError, match="truncated or corrupt"):
        bag_image_topics(path)


def test_missing_and_unknown_paths(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such bag"):
        list(iter_bag_images(tmp_path / "none.bag"))
    text = tmp_path / "notes.txt"
    text.write_text("hello")
    with pytest.raises(InputError, match="not a bag"):
        bag_image_topics(text)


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


# -- reading other encodings, written by rosbags directly ---------------------------------------

ROS1 = get_typestore(Stores.ROS1_NOETIC)


def _ros1_bag(path: Path, messages: list[tuple[str, str, object]]) -> Path:
    with Writer1(path) as writer:
        connections: dict[str, object] = {}
        for index, (topic, msgtype, message) in enumerate(messages):
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msgtype, typestore=ROS1)
            writer.write(connections[topic], 1000 + index, ROS1.serialize_ros1(message, msgtype))
    return path


def _header(sec: int = 3, nanosec: int = 500):
    return ROS1.types["std_msgs/msg/Header"](
        seq=0, stamp=ROS1.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec),
        frame_id="cam",
    )  # fmt: skip


def _image(encoding: str, height: int, width: int, step: int, data: np.ndarray, big: int = 0):
    return ROS1.types["sensor_msgs/msg/Image"](
        header=_header(), height=height, width=width, encoding=encoding, is_bigendian=big,
        step=step, data=np.ascontiguousarray(data, dtype=np.uint8).reshape(-1),
    )  # fmt: skip


def test_mono8_with_step_padding(tmp_path: Path) -> None:
    # 3 rows of 5 pixels stored in rows of 8 bytes: the 3 padding bytes per row are dropped.
    pixels = np.arange(15, dtype=np.uint8).reshape(3, 5)
    rows = np.full((3, 8), 255, dtype=np.uint8)
    rows[:, :5] = pixels
    path = _ros1_bag(tmp_path / "p.bag", [("/img", "sensor_msgs/msg/Image",
                                             _image("mono8", 3, 5, 8, rows))])  # fmt: skip
    ((stamp_s, frame),) = list(iter_bag_images(path))
    np.testing.assert_array_equal(frame, pixels)
    assert stamp_s == pytest.approx(3.0000005)  # header stamp 3 s + 500 ns


def test_mono16_scaled_and_colour_converted(tmp_path: Path) -> None:
    # mono16 little endian: 0 -> 0, 65535 -> 255, 257 * v -> v (fixed 255 / 65535 scale).
    values16 = np.array([[0, 65535, 257 * 100]], dtype="<u2")
    big16 = np.array([[257 * 7, 257 * 200, 0]], dtype=">u2")
    # rgb8 / bgr8 gray pixels (v, v, v) stay v; pure red differs by channel order.
    gray = np.array([[[10, 10, 10], [200, 200, 200]]], dtype=np.uint8)
    red_rgb = np.array([[[255, 0, 0]]], dtype=np.uint8)
    messages = [
        ("/a", "sensor_msgs/msg/Image", _image("mono16", 1, 3, 6, values16.view(np.uint8))),
        ("/b", "sensor_msgs/msg/Image", _image("mono16", 1, 3, 6, big16.view(np.uint8), big=1)),
        ("/c", "sensor_msgs/msg/Image", _image("rgb8", 1, 2, 6, gray)),
        ("/d", "sensor_msgs/msg/Image", _image("rgb8", 1, 1, 3, red_rgb)),
        ("/e", "sensor_msgs/msg/Image", _image("bgr8", 1, 1, 3, red_rgb)),
    ]
    path = _ros1_bag(tmp_path / "e.bag", messages)
    frames = {topic: next(iter(iter_bag_images(path, topic=topic)))[1] for topic, _, _ in messages}
    np.testing.assert_array_equal(frames["/a"], [[0, 255, 100]])
    np.testing.assert_array_equal(frames["/b"], [[7, 200, 0]])
    np.testing.assert_array_equal(frames["/c"], [[10, 200]])
    # OpenCV's gray weights: 0.299 R for red in RGB order, 0.114 B when the bytes mean BGR.
    assert int(frames["/d"][0, 0]) == 76
    assert int(frames["/e"][0, 0]) == 29


def test_compressed_image(tmp_path: Path) -> None:
    pixels = (np.arange(48, dtype=np.uint8).reshape(6, 8) * 5).astype(np.uint8)
    ok, png = cv2.imencode(".png", pixels)
    assert ok
    message = ROS1.types["sensor_msgs/msg/CompressedImage"](
        header=_header(), format="png", data=png.reshape(-1)
    )
    topic = ("/cam/compressed", "sensor_msgs/msg/CompressedImage", message)
    path = _ros1_bag(tmp_path / "c.bag", [topic])
    assert bag_image_topics(path) == ["/cam/compressed"]
    ((_, frame),) = list(iter_bag_images(path))
    np.testing.assert_array_equal(frame, pixels)  # PNG is lossless


def test_bad_encoding_and_bad_size(tmp_path: Path) -> None:
    data = np.zeros(4, dtype=np.uint8)
    messages = [
        ("/yuv", "sensor_msgs/msg/Image", _image("yuv422", 1, 2, 4, data)),
        ("/short", "sensor_msgs/msg/Image", _image("mono8", 2, 4, 4, data)),
    ]
    path = _ros1_bag(tmp_path / "x.bag", messages)
    with pytest.raises(InputError, match=r"encoding 'yuv422' is not supported"):
        list(iter_bag_images(path, topic="/yuv"))
    with pytest.raises(
        InputError, match=r"/short message 0: .* data: expected .* = 8 bytes, got 4"
    ):
        list(iter_bag_images(path, topic="/short"))


def test_several_topics_need_a_choice(tmp_path: Path) -> None:
    data = np.zeros(4, dtype=np.uint8)
    messages = [
        ("/left", "sensor_msgs/msg/Image", _image("mono8", 2, 2, 2, data)),
        ("/right", "sensor_msgs/msg/Image", _image("mono8", 2, 2, 2, data)),
    ]
    path = _ros1_bag(tmp_path / "s.bag", messages)
    with pytest.raises(InputError, match=r"several image topics \(/left, /right\)"):
        iter_bag_images(path)
    assert len(list(iter_bag_images(path, topic="/right"))) == 1


def test_no_image_topic(tmp_path: Path) -> None:
    path = tmp_path / "t"
    store = get_typestore(Stores.ROS2_HUMBLE)
    twist_type = "geometry_msgs/msg/Twist"
    vector3 = store.types["geometry_msgs/msg/Vector3"]
    twist = store.types[twist_type](linear=vector3(1.0, 0.0, 0.0), angular=vector3(0.0, 0.0, 0.0))
    with Writer2(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connection = writer.add_connection("/cmd", twist_type, typestore=store)
        writer.write(connection, 5, store.serialize_cdr(twist, twist_type))
    assert bag_image_topics(path) == []
    with pytest.raises(InputError, match="holds no sensor_msgs Image or CompressedImage topic"):
        iter_bag_images(path)


def test_unstamped_header_falls_back_to_bag_time(tmp_path: Path) -> None:
    message = _image("mono8", 1, 1, 1, np.zeros(1, dtype=np.uint8))
    message.header.stamp.sec = 0
    message.header.stamp.nanosec = 0
    path = _ros1_bag(tmp_path / "u.bag", [("/img", "sensor_msgs/msg/Image", message)])
    ((stamp_s, _),) = list(iter_bag_images(path))
    assert stamp_s == pytest.approx(1000e-9)  # the bag time the helper wrote


def test_sqlite3_rosbag2_folder_and_db3_file(tmp_path: Path) -> None:
    # rosbag2's other storage: written by rosbags directly, read as a folder and as the file.
    store = get_typestore(Stores.ROS2_HUMBLE)
    pixels = np.arange(12, dtype=np.uint8).reshape(3, 4)
    time = store.types["builtin_interfaces/msg/Time"](sec=2, nanosec=0)
    header = store.types["std_msgs/msg/Header"](stamp=time, frame_id="cam")
    image = store.types["sensor_msgs/msg/Image"](
        header=header, height=3, width=4, encoding="mono8", is_bigendian=0, step=4,
        data=pixels.reshape(-1),
    )  # fmt: skip
    path = tmp_path / "sq"
    with Writer2(path, version=9, storage_plugin=StoragePlugin.SQLITE3) as writer:
        connection = writer.add_connection("/front/image_raw", image.__msgtype__, typestore=store)
        writer.write(connection, 7, store.serialize_cdr(image, image.__msgtype__))
    for source in (path, path / "sq.db3"):
        ((stamp_s, frame),) = list(iter_bag_images(source))
        assert stamp_s == 2.0
        np.testing.assert_array_equal(frame, pixels)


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


# -- one writer, one type-store policy ------------------------------------------------------------


def test_the_type_store_policy_is_one_function(written: Path) -> None:
    ros1, ros2 = typestore_for(ros1=True), typestore_for(ros1=False)
    assert "seq" in ros1.types["std_msgs/msg/Header"].__dataclass_fields__  # ROS 1 (Noetic)
    kilted = get_typestore(Stores.ROS2_KILTED)
    image = "sensor_msgs/msg/Image"
    assert ros2.generate_msgdef(image, ros_version=2) == kilted.generate_msgdef(
        image, ros_version=2
    )
    assert typestore_for(ros1=False) is not ros2  # a fresh store: callers may register types
    # Every bag written carries the policy's definitions.
    ros1_written = written.suffix == ".bag"
    store = typestore_for(ros1=ros1_written)
    with AnyReader([written]) as reader:
        connection = next(c for c in reader.connections if c.msgtype == image)
        expected = store.generate_msgdef(image, ros_version=1 if ros1_written else 2)[0]
        assert connection.msgdef.data == expected
    # Nothing else in the package chooses a type store.
    src = Path(taunav.__file__).parent
    choosers = [
        p.relative_to(src).as_posix()
        for p in src.rglob("*.py")
        if "Stores." in p.read_text(encoding="utf-8")
    ]
    assert choosers == ["io/bags.py"]


def _custom_types() -> dict[str, Any]:
    return get_types_from_msg("float32 value\nstring label\n", "taunav_test/msg/Reading")


@pytest.mark.parametrize("name", ["out.bag", "out", "out.mcap"])
def test_message_writer_writes_any_messages_that_read_back(tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    with MessageBagWriter(path, types=_custom_types()) as bag:
        reading = bag.types["taunav_test/msg/Reading"]
        vector3 = bag.types["geometry_msgs/msg/Vector3"]
        bag.connect("/declared", "geometry_msgs/msg/Twist")  # listed without any message
        bag.write("/reading", "taunav_test/msg/Reading", 5, reading(value=1.5, label="a"))
        bag.write("/reading", "taunav_test/msg/Reading", 7, reading(value=2.5, label="b"))
        bag.write("/vector", "geometry_msgs/msg/Vector3", 7, vector3(x=1.0, y=2.0, z=3.0))
    assert [p.name for p in tmp_path.iterdir()] == [name]
    with AnyReader([path]) as reader:
        assert sorted(c.topic for c in reader.connections) == ["/declared", "/reading", "/vector"]
        got: list[tuple[str, int, Any]] = [
            (c.topic, t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()
        ]
    assert [(topic, t) for topic, t, _ in got] == [("/reading", 5), ("/reading", 7), ("/vector", 7)]
    assert [(m.value, m.label) for _, _, m in got[:2]] == [(1.5, "a"), (2.5, "b")]
    assert (got[2][2].x, got[2][2].z) == (1.0, 3.0)


def _vector(bag: MessageBagWriter) -> object:
    return bag.types["geometry_msgs/msg/Vector3"](x=1.0, y=0.0, z=0.0)


def test_message_writer_staging_dir(tmp_path: Path) -> None:
    # Built in tmp_path: the folder out/ appears only with the finished bag, or never.
    path = tmp_path / "out" / "replay.mcap"
    with MessageBagWriter(path, staging_dir=tmp_path) as bag:
        bag.write("/v", "geometry_msgs/msg/Vector3", 1, _vector(bag))
        assert not (tmp_path / "out").exists()
        assert [p.name[:5] for p in tmp_path.iterdir()] == [".out."]
    assert [p.name for p in tmp_path.iterdir()] == ["out"]
    with AnyReader([path]) as reader:
        assert len(list(reader.messages())) == 1
    with (
        pytest.raises(RuntimeError, match="crash"),
        MessageBagWriter(tmp_path / "other" / "x.mcap", staging_dir=tmp_path),
    ):
        raise RuntimeError("crash")
    assert [p.name for p in tmp_path.iterdir()] == ["out"]
    with pytest.raises(InputError, match="expected a folder that holds"):
        MessageBagWriter(tmp_path / "a.mcap", staging_dir=tmp_path / "elsewhere")
    bag = MessageBagWriter(tmp_path / "closed.mcap")
    bag.close(keep=False)
    with pytest.raises(InputError, match="the bag writer is closed"):
        bag.write("/v", "geometry_msgs/msg/Vector3", 1, _vector(bag))
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


@pytest.mark.parametrize(
    ("storage", "definitions"),
    [(StoragePlugin.MCAP, True), (StoragePlugin.SQLITE3, True), (StoragePlugin.SQLITE3, False)],
    ids=["mcap", "db3", "db3-without-definitions"],
)
def test_bags_recorded_under_humble_still_read(
    tmp_path: Path, storage: StoragePlugin, definitions: bool
) -> None:
    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    pixels = np.arange(6, dtype=np.uint8).reshape(2, 3)
    time = types["builtin_interfaces/msg/Time"](sec=9, nanosec=0)
    image = types["sensor_msgs/msg/Image"](
        header=types["std_msgs/msg/Header"](stamp=time, frame_id="cam"), height=2, width=3,
        encoding="mono8", is_bigendian=0, step=3, data=pixels.reshape(-1),
    )  # fmt: skip
    path = tmp_path / "humble"
    with Writer2(path, version=8, storage_plugin=storage) as writer:
        connection = writer.add_connection("/front/image_raw", image.__msgtype__, typestore=store)
        writer.write(connection, 3, store.serialize_cdr(image, image.__msgtype__))
    if not definitions:
        # An older rosbag2 database: no definitions, the reader's default type store decodes.
        with sqlite3.connect(path / "humble.db3") as database:
            database.execute("DELETE FROM message_definitions")
    ((stamp_s, frame),) = list(iter_bag_images(path))
    assert stamp_s == 9.0
    np.testing.assert_array_equal(frame, pixels)
