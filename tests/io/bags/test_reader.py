"""Reading bags (taunav.io.bags.reader): topics, encodings, storages, errors."""

from __future__ import annotations

import sqlite3
from typing import TYPE_CHECKING

import cv2
import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore

from taunav import InputError
from taunav.io.bags import bag_image_topics, iter_bag_images, write_ros1_bag, write_ros2_bag

from .support import samples

if TYPE_CHECKING:
    from pathlib import Path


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
