"""Fuzzing bag reading: small real bags (ROS 1 .bag, ROS 2 .mcap), truncated and corrupted.

The bags are written once with taunav's writers (rosbags underneath): five 24x32 frames. A
fuzzer then cuts a file short, overwrites a few bytes, or both, and reads every frame back
through :func:`taunav.io.bags.iter_bag_images` (and lists the topics). The answer is frames
of the written size or an InputError naming the file: never a bare error from rosbags, the
decompressors or struct, and never a hang.
"""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import strategies as st

from taunav.errors import InputError, TaunavError
from taunav.io.bags import bag_image_topics, iter_bag_images
from tests.fuzz.support import fuzz
from tests.io.bags.support import WRITERS, H, W, samples

KINDS = ["ros1", "ros2-mcap"]


@functools.cache
def _bag_bytes(kind: str) -> bytes:
    write, name = WRITERS[kind]
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / name
        assert write(path, samples()) == 5
        return path.read_bytes()


@st.composite
def damaged(draw: st.DrawFn) -> tuple[str, bytes]:
    kind = draw(st.sampled_from(KINDS))
    blob = bytearray(_bag_bytes(kind))
    for _ in range(draw(st.integers(0, 6))):
        at = draw(st.integers(0, len(blob) - 1))
        blob[at : at + 4] = draw(st.binary(min_size=1, max_size=4))
    if draw(st.booleans()):
        blob = blob[: draw(st.integers(0, len(blob)))]
    return kind, bytes(blob)


def _check_error(error: TaunavError, source: str) -> None:
    assert isinstance(error, InputError), repr(error)
    assert source in str(error), error


def _read(case: tuple[str, bytes]) -> None:
    kind, blob = case
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / WRITERS[kind][1]
        path.write_bytes(blob)
        try:
            bag_image_topics(path)
            frames = list(iter_bag_images(path))
        except TaunavError as exc:
            _check_error(exc, str(path))
            return
    for stamp_s, frame in frames:
        assert np.isfinite(stamp_s)
        assert frame.dtype == np.uint8
        assert frame.ndim == 2


test_damaged_bag, test_damaged_bag_deep = fuzz(damaged(), examples=40)(_read)


def test_the_intact_bags_read_back() -> None:
    # The fuzzers' starting point reads: five frames of the written size.
    for kind in KINDS:
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / WRITERS[kind][1]
            path.write_bytes(_bag_bytes(kind))
            frames = list(iter_bag_images(path))
        assert [frame.shape for _, frame in frames] == [(H, W)] * 5


@pytest.mark.parametrize(("length", "error"), [(2**62, "MemoryError"),
                                               (2**63 + 26, "OverflowError")])  # fmt: skip
def test_a_length_field_of_exabytes_is_an_input_error(
    tmp_path: Path, length: int, error: str
) -> None:
    # The fuzzers' cases: the MCAP header record's uint64 length overwritten; the reader asked
    # for 4 EiB at once (a bare MemoryError), or for more than read() takes (OverflowError).
    blob = bytearray(_bag_bytes("ros2-mcap"))
    assert blob[8] == 0x01  # magic (8 bytes), then the header record: opcode 1, uint64 length
    blob[9:17] = length.to_bytes(8, "little")
    path = tmp_path / "episode.mcap"
    path.write_bytes(bytes(blob))
    with pytest.raises(InputError, match=rf"episode.mcap: cannot read the bag .*{error}"):
        bag_image_topics(path)
