"""Tests of video and image-folder reading and atomic MP4 writing."""

from __future__ import annotations

import av
import cv2
import numpy as np
import pytest

from taunav.errors import InputError
from taunav.io.atomic import atomic_path, write_text_atomic
from taunav.io.video import VIDEO_CODEC, VideoWriter, iter_frames, video_codec


def _frames(n: int) -> list[np.ndarray]:
    rng = np.random.default_rng(0)
    return [rng.integers(0, 255, (48, 64), dtype=np.uint8) for _ in range(n)]


def test_video_round_trip_frame_count_and_stamps(tmp_path) -> None:
    path = tmp_path / "v.mp4"
    with VideoWriter(path, fps=20.0, size_px=(64, 48)) as writer:
        for frame in _frames(7):
            writer.write(frame)
    read = list(iter_frames(path))
    assert len(read) == 7
    # stamps are index / fps with the file's own rate
    assert [s for _, s in read] == pytest.approx([i / 20.0 for i in range(7)])
    assert read[0][0].shape[:2] == (48, 64)


def test_writer_leaves_nothing_on_error(tmp_path) -> None:
    path = tmp_path / "v.mp4"
    with pytest.raises(RuntimeError), VideoWriter(path, fps=10.0, size_px=(64, 48)) as writer:
        writer.write(_frames(1)[0])
        raise RuntimeError
    assert list(tmp_path.iterdir()) == []


def test_writer_rejects_wrong_size_and_dtype(tmp_path) -> None:
    with VideoWriter(tmp_path / "v.mp4", fps=10.0, size_px=(64, 48)) as writer:
        with pytest.raises(InputError, match="32x16"):
            writer.write(np.zeros((16, 32), np.uint8))
        with pytest.raises(InputError, match="uint8"):
            writer.write(np.zeros((48, 64), np.float32))
        writer.write(np.zeros((48, 64), np.uint8))


def test_image_folder_needs_fps_and_sorts_by_name(tmp_path) -> None:
    for i, frame in enumerate(_frames(3)):
        cv2.imwrite(str(tmp_path / f"f{i:03d}.png"), frame + i)
    with pytest.raises(InputError, match="--fps"):
        list(iter_frames(tmp_path))
    read = list(iter_frames(tmp_path, fps=10.0))
    assert [s for _, s in read] == pytest.approx([0.0, 0.1, 0.2])
    assert np.array_equal(read[2][0], _frames(3)[2] + 2)


@pytest.mark.parametrize("name", ["missing.mp4", "missing_dir"])
def test_missing_input(tmp_path, name: str) -> None:
    with pytest.raises(InputError, match="no such file"):
        list(iter_frames(tmp_path / name))


def test_unreadable_video(tmp_path) -> None:
    path = tmp_path / "bad.mp4"
    path.write_bytes(b"not a video at all")
    with pytest.raises(InputError, match=r"bad\.mp4"):
        list(iter_frames(path, fps=10.0))


def test_empty_folder_and_bad_fps(tmp_path) -> None:
    with pytest.raises(InputError, match="holds no images"):
        list(iter_frames(tmp_path, fps=10.0))
    with pytest.raises(InputError, match="positive frame rate"):
        list(iter_frames(tmp_path, fps=0.0))


def test_atomic_text(tmp_path) -> None:
    path = tmp_path / "sub" / "a.txt"
    write_text_atomic(path, "hello")
    assert path.read_text() == "hello"
    with pytest.raises(ValueError, match="boom"), atomic_path(path) as tmp:
        tmp.write_text("half")
        raise ValueError("boom")
    assert path.read_text() == "hello"
    assert sorted(p.name for p in path.parent.iterdir()) == ["a.txt"]


@pytest.mark.parametrize(("size_px", "fps"), [((64, 48), 20.0), ((63, 47), 29.97)])
def test_written_video_is_h264_that_browsers_play(tmp_path, size_px, fps) -> None:
    # Browsers play H.264 in MP4 (yuv420p), not OpenCV's default MPEG-4 Part 2 (mp4v).
    path = tmp_path / "v.mp4"
    width, height = size_px
    with VideoWriter(path, fps=fps, size_px=size_px) as writer:
        for frame in _frames(5):
            writer.write(np.ascontiguousarray(frame[:height, :width]))
        writer.write(np.zeros((height, width, 3), np.uint8))  # BGR frames too
    assert video_codec(path) == VIDEO_CODEC == "h264"
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        assert stream.codec_context.pix_fmt == "yuv420p"
        assert stream.codec_context.profile in {"High", "Main", "Constrained Baseline"}
        assert float(stream.average_rate) == pytest.approx(fps, rel=1e-3)
        decoded = [f.to_ndarray(format="gray") for f in container.decode(stream)]
    assert len(decoded) == 6
    # odd sizes are padded to even by one black column/row
    assert decoded[0].shape == (height + height % 2, width + width % 2)
    # lossy, but close: the mean absolute error of a random frame stays small at crf 23
    first = _frames(1)[0][:height, :width].astype(float)
    assert float(np.mean(np.abs(decoded[0][:height, :width] - first))) < 40.0
    # the index is at the front: 'moov' precedes 'mdat' (progressive playback in a browser)
    data = path.read_bytes()
    assert data.index(b"moov") < data.index(b"mdat")


def test_video_codec_of_a_non_video(tmp_path) -> None:
    path = tmp_path / "x.mp4"
    path.write_bytes(b"nothing")
    with pytest.raises(InputError, match=r"x\.mp4"):
        video_codec(path)
