"""One image decoder (taunav.io.images): live ROS messages and bag messages decode the same."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import cv2
import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore

import taunav
from taunav import InputError
from taunav.io.bags import iter_bag_images
from taunav.io.images import SUPPORTED_ENCODINGS, decode_image
from taunav.ros.convert import CompressedImageData, ImageData, compressed_to_array, image_to_array

ROS1 = get_typestore(Stores.ROS1_NOETIC)
ROS2 = get_typestore(Stores.ROS2_KILTED)
_IMAGE = "sensor_msgs/msg/Image"
_COMPRESSED = "sensor_msgs/msg/CompressedImage"
_BYTES_PER_PIXEL = {"mono8": 1, "8uc1": 1, "mono16": 2, "16uc1": 2, "bgr8": 3, "8uc3": 3,
                    "rgb8": 3, "bgra8": 4, "rgba8": 4}  # fmt: skip


def _header(store: Any) -> Any:
    time = store.types["builtin_interfaces/msg/Time"](sec=4, nanosec=0)
    if store is ROS1:
        return store.types["std_msgs/msg/Header"](seq=0, stamp=time, frame_id="cam")
    return store.types["std_msgs/msg/Header"](stamp=time, frame_id="cam")


def _bag_frames(tmp_path: Path, ros1: bool, msgtype: str, fields: dict[str, Any]) -> list[Any]:
    store = ROS1 if ros1 else ROS2
    message = store.types[msgtype](header=_header(store), **fields)
    if ros1:
        path = tmp_path / "one.bag"
        with Writer1(path) as writer1:
            connection = writer1.add_connection("/cam", msgtype, typestore=store)
            writer1.write(connection, 1, store.serialize_ros1(message, msgtype))
    else:
        path = tmp_path / "one"
        with Writer2(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer2:
            connection = writer2.add_connection("/cam", msgtype, typestore=store)
            writer2.write(connection, 1, store.serialize_cdr(message, msgtype))
    return [frame for _, frame in iter_bag_images(path, topic="/cam")]


def _image_fields(encoding: str, *, height: int, width: int, pad: int, seed: int) -> dict[str, Any]:
    step = width * _BYTES_PER_PIXEL[encoding.lower()] + pad
    data = np.random.default_rng(seed).integers(0, 256, step * height, dtype=np.uint8)
    return {"height": height, "width": width, "encoding": encoding, "is_bigendian": 0,
            "step": step, "data": data}  # fmt: skip


@pytest.mark.parametrize("ros1", [True, False], ids=["ros1", "ros2"])
@pytest.mark.parametrize("encoding", SUPPORTED_ENCODINGS)
@pytest.mark.parametrize("pad", [0, 3])
def test_every_encoding_decodes_the_same_live_and_from_a_bag(
    tmp_path: Path, ros1: bool, encoding: str, pad: int
) -> None:
    fields = _image_fields(encoding, height=5, width=7, pad=pad, seed=len(encoding) + pad)
    live = image_to_array(ImageData(stamp_s=4.0, frame_id="cam", **{
        **fields, "data": fields["data"].tobytes(), "is_bigendian": False}))  # fmt: skip
    (from_bag,) = _bag_frames(tmp_path, ros1, _IMAGE, fields)
    assert live.shape == (5, 7)
    assert live.dtype == from_bag.dtype == np.uint8
    np.testing.assert_array_equal(from_bag, live)


def test_big_endian_mono16_decodes_the_same(tmp_path: Path) -> None:
    values = np.array([[0, 257, 257 * 100, 65535]], dtype=">u2")
    fields: dict[str, Any] = {"height": 1, "width": 4, "encoding": "mono16", "is_bigendian": 1,
                              "step": 8, "data": values.view(np.uint8).reshape(-1)}  # fmt: skip
    live = image_to_array(ImageData(stamp_s=0.0, **{
        **fields, "data": fields["data"].tobytes(), "is_bigendian": True}))  # fmt: skip
    (from_bag,) = _bag_frames(tmp_path, False, _IMAGE, fields)
    assert live.tolist() == from_bag.tolist() == [[0, 1, 100, 255]]


def test_compressed_decodes_the_same(tmp_path: Path) -> None:
    pixels = (np.arange(48, dtype=np.uint8).reshape(6, 8) * 5).astype(np.uint8)
    ok, png = cv2.imencode(".png", pixels)
    assert ok
    live = compressed_to_array(CompressedImageData(stamp_s=0.0, format="png", data=png.tobytes()))
    (from_bag,) = _bag_frames(tmp_path, True, _COMPRESSED, {"format": "png", "data": png})
    np.testing.assert_array_equal(live, pixels)
    np.testing.assert_array_equal(from_bag, pixels)
    (tmp_path / "bad").mkdir()
    with pytest.raises(InputError, match=r"/cam message 0: compressed image \('png', 3 bytes\)"):
        _bag_frames(tmp_path / "bad", True, _COMPRESSED, {"format": "png", "data": png[:3]})


@pytest.mark.parametrize("ros1", [True, False], ids=["ros1", "ros2"])
@pytest.mark.parametrize(
    ("size", "shortfall"),
    [(5 * 8 - 1, "got 39"), (4 * 8 + 7, "got 39"), (8, "got 8")],  # 39: only the last row's pad
)
def test_short_data_is_refused_from_a_bag_like_live(
    tmp_path: Path, ros1: bool, size: int, shortfall: str
) -> None:
    # 5 rows of 7 mono8 pixels in rows of 8 bytes: 40 bytes; fewer is refused on both paths
    # (a bag used to zero-pad, even the last row's padding byte).
    data = np.arange(size, dtype=np.uint8)
    fields: dict[str, Any] = {"height": 5, "width": 7, "encoding": "mono8", "is_bigendian": 0,
                              "step": 8, "data": data}  # fmt: skip
    expected = rf"image 7x5 mono8: data: expected step x height = 8 x 5 = 40 bytes, {shortfall}"
    with pytest.raises(InputError, match=r"^/cam: " + expected) as live:
        image_to_array(ImageData(stamp_s=0.0, **{**fields, "data": data.tobytes()}), where="/cam")
    with pytest.raises(InputError, match=r"one(\.bag)?: /cam message 0: " + expected) as bag:
        _bag_frames(tmp_path, ros1, _IMAGE, fields)
    assert str(live.value).split("/cam: ", 1)[1] == str(bag.value).split("message 0: ", 1)[1]


def _fields(data: bytes, *, height: int, width: int, encoding: str, step: int) -> Any:
    return SimpleNamespace(
        data=data, height=height, width=width, encoding=encoding, step=step, is_bigendian=False
    )


def test_long_data_and_short_step_are_refused() -> None:
    with pytest.raises(InputError, match=r"x: image 2x2 mono8: data: expected .* = 4 bytes, got 5"):
        decode_image(_fields(bytes(5), height=2, width=2, encoding="mono8", step=2), where="x")
    with pytest.raises(InputError, match=r"x: image 2x2 bgr8: step: expected >= 6 bytes"):
        decode_image(_fields(bytes(8), height=2, width=2, encoding="bgr8", step=4), where="x")


def test_unpadded_mono8_is_a_view_of_the_data() -> None:
    message = _fields(bytes(range(6)), height=2, width=3, encoding="MONO8", step=3)
    frame = decode_image(message, where="x")
    assert frame.tolist() == [[0, 1, 2], [3, 4, 5]]
    assert not frame.flags.writeable


def test_the_live_decoder_does_not_import_bags_video_or_the_simulator() -> None:
    # taunav.ros imports taunav.io.images, never the reverse, and that costs no PyAV/rosbags.
    code = (
        "import sys, taunav.ros.convert, taunav.io; "
        "heavy = [m for m in ('av', 'rosbags', 'taunav.io.bags', 'taunav.io.video', "
        "'taunav.sim') if m in sys.modules]; assert not heavy, heavy; "
        "assert taunav.io.iter_bag_images.__module__ == 'taunav.io.bags.reader'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
    for source in (Path(taunav.__file__).parent / "io").rglob("*.py"):
        tree = ast.parse(source.read_text(encoding="utf-8"))
        imported = [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
        imported += [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
        assert not [m for m in imported if m.startswith("taunav.ros")], source.name
