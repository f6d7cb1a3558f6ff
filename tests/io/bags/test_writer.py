"""The bag writer (taunav.io.bags.writer): one type-store policy, any messages, staging."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

import taunav
from taunav import InputError
from taunav.io.bags import MessageBagWriter, typestore_for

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
    assert choosers == ["io/bags/writer.py"]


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
