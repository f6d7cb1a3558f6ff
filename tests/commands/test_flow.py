from __future__ import annotations

import argparse
import csv
from typing import TYPE_CHECKING

import cv2
import numpy as np
import pytest

from taunav.commands import flow
from taunav.io.bags import BagSample, write_ros2_bag
from taunav.sim import CameraConfig, make

from ..perception.synth import texture, zoom

if TYPE_CHECKING:
    from pathlib import Path

W, H = 320, 240
N_FRAMES = 6
SCALE = 1.03  # zoom per frame


def run(argv: list[str]) -> int:
    parser = argparse.ArgumentParser()
    flow.add_arguments(parser)
    return flow.main(parser.parse_args(argv))


def frames() -> list[np.ndarray]:
    base = texture(np.random.default_rng(5), width_px=W, height_px=H)
    return [zoom(base, SCALE**k) for k in range(N_FRAMES)]


@pytest.fixture
def video(tmp_path: Path) -> Path:
    path = tmp_path / "zoom.mp4"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"mp4v"), 30.0, (W, H))
    assert writer.isOpened()
    for frame in frames():
        writer.write(cv2.cvtColor(frame, cv2.COLOR_GRAY2BGR))
    writer.release()
    return path


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    path = tmp_path / "images"
    path.mkdir()
    for index, frame in enumerate(frames()):
        cv2.imwrite(str(path / f"frame_{index:04d}.png"), frame)
    return path


def read_csv(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    with path.open(newline="", encoding="utf-8") as handle:
        reader = csv.DictReader(handle)
        return list(reader.fieldnames or []), list(reader)


def test_video_gives_one_row_per_frame_after_the_first_and_a_video(video, tmp_path, capsys):
    out = tmp_path / "out"
    assert run([str(video), "--out", str(out), "--no-progress"]) == 0
    columns, rows = read_csv(out / "taus.csv")
    assert tuple(columns) == flow.CSV_COLUMNS
    assert [int(r["frame"]) for r in rows] == list(range(1, N_FRAMES))
    assert float(rows[0]["stamp_s"]) == pytest.approx(1 / 30)
    # Lossy video: outer regions within 10% of s dt / (s - 1) = 1.03 / 30 / 0.03 = 1.144 s.
    for row in rows:
        assert float(row["tau_far_left_s"]) == pytest.approx(SCALE / 30 / (SCALE - 1), rel=0.1)
        assert int(row["n_far_left"]) >= 10
    capture = cv2.VideoCapture(str(out / "annotated.mp4"))
    assert int(capture.get(cv2.CAP_PROP_FRAME_COUNT)) == N_FRAMES
    ok, image = capture.read()
    capture.release()
    assert ok
    assert image.shape == (H, W, 3)
    assert capsys.readouterr().err == ""


def test_image_folder_with_fps_thesis_mode_and_principal_point(folder, tmp_path):
    out = tmp_path / "out"
    argv = [str(folder), "--out", str(out), "--fps", "10", "--mode", "thesis", "--no-progress"]
    assert run([*argv, "--principal-point", f"{(W - 1) / 2},{(H - 1) / 2}"]) == 0
    _, rows = read_csv(out / "taus.csv")
    assert len(rows) == N_FRAMES - 1
    assert [float(r["stamp_s"]) for r in rows] == pytest.approx([0.1 * k for k in range(1, 6)])
    # Lossless frames: s dt / (s - 1) = 1.03 * 0.1 / 0.03 = 3.433 s within 2%.
    for row in rows:
        for name in ("far_left", "left", "right", "far_right"):
            assert float(row[f"tau_{name}_s"]) == pytest.approx(3.4333, rel=0.02)
        # The centre (1/12 of the width) gets too few features here: an empty cell.
        if row["tau_centre_s"] == "":
            assert int(row["n_centre"]) < 10
    assert (out / "annotated.mp4").stat().st_size > 0


def test_uniform_frames_give_empty_cells(tmp_path):
    folder = tmp_path / "flat"
    folder.mkdir()
    for index in range(3):
        cv2.imwrite(str(folder / f"{index}.png"), np.full((H, W), 100, np.uint8))
    out = tmp_path / "out"
    assert run([str(folder), "--out", str(out), "--fps", "5", "--no-progress"]) == 0
    lines = (out / "taus.csv").read_text(encoding="utf-8").splitlines()
    assert lines[1:] == ["1,0.2,,,,,,0,0,0,0,0", "2,0.4,,,,,,0,0,0,0,0"]


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ([], "no such file or folder"),
        (["--fps", "zero"], "--fps"),
        (["--principal-point", "1;2"], "--principal-point"),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, extra, message):
    out = tmp_path / "out"
    assert run([str(tmp_path / "missing.mp4"), "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert message in err
    assert not (out / "taus.csv").exists()


def test_folder_without_fps_and_unreadable_video_exit_2(folder, tmp_path, capsys):
    assert run([str(folder), "--out", str(tmp_path / "a"), "--no-progress"]) == 2
    assert "--fps" in capsys.readouterr().err
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(b"not a video")
    assert run([str(junk), "--out", str(tmp_path / "b"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert not (tmp_path / "b" / "taus.csv").exists()
    assert not (tmp_path / "b" / "annotated.mp4").exists()


def test_flow_reads_a_ros2_bag(tmp_path) -> None:
    # A recorded simulator bag goes through the same pipeline: one CSV row per frame after
    # the first, with the bag's own stamps.
    env = make("corridor", camera=CameraConfig(width_px=188, height_px=120, rate_hz=30.0))
    frame, info = env.reset(seed=0)
    samples = [BagSample(stamp_s=info["stamp_s"], image=frame)]
    for _ in range(5):
        frame, _, _, info = env.step((0.5, 0.0))
        samples.append(BagSample(stamp_s=info["stamp_s"], image=frame))
    bag = tmp_path / "rec.mcap"
    write_ros2_bag(bag, samples)
    parser = argparse.ArgumentParser()
    flow.add_arguments(parser)
    out = tmp_path / "out"
    assert flow.main(parser.parse_args([str(bag), "--out", str(out), "--no-progress"])) == 0
    with (out / "taus.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 5
    assert float(rows[-1]["stamp_s"]) == pytest.approx(5 / 30.0, abs=1e-6)
    assert (out / "annotated.mp4").stat().st_size > 0


def test_flow_bag_without_the_topic_exits_2(tmp_path, capsys) -> None:
    bag = tmp_path / "rec.mcap"
    write_ros2_bag(bag, [BagSample(stamp_s=0.0, image=np.zeros((8, 8), np.uint8))])
    parser = argparse.ArgumentParser()
    flow.add_arguments(parser)
    args = parser.parse_args([str(bag), "--out", str(tmp_path / "o"), "--image-topic", "/x"])
    assert flow.main(args) == 2
    err = capsys.readouterr().err
    assert "/front/image_raw" in err
    assert len(err.strip().splitlines()) == 1


def test_set_and_config_reach_perception(folder, tmp_path, capsys):
    base = [str(folder), "--fps", "10", "--no-progress"]
    # --set perception.mode=thesis is --mode thesis: the same taus.csv
    assert run([*base, "--out", str(tmp_path / "a"), "--mode", "thesis"]) == 0
    assert run([*base, "--out", str(tmp_path / "b"), "--set", "perception.mode=thesis"]) == 0
    a = (tmp_path / "a" / "taus.csv").read_text(encoding="utf-8")
    assert a == (tmp_path / "b" / "taus.csv").read_text(encoding="utf-8")
    # tau.min_count above any region's feature count leaves every region empty
    config = tmp_path / "flow.yaml"
    config.write_text("tau:\n  min_count: 100000\nperception:\n  detector: fast\n", "utf-8")
    assert run([*base, "--out", str(tmp_path / "c"), "--config", str(config)]) == 0
    _, rows = read_csv(tmp_path / "c" / "taus.csv")
    assert all(row["tau_far_left_s"] == "" and int(row["n_far_left"]) > 0 for row in rows)
    # a key of another section is validated, then reported as not used
    assert run([*base, "--out", str(tmp_path / "d"), "--set", "spa.alpha_s=0.3"]) == 0
    assert "not used by flow: spa.alpha_s" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--set", "perception.detectr=orb"], "did you mean 'perception.detector'"),
        (["--set", "perception.detector=sift"], "perception.detector"),
        (["--mode", "tracked", "--set", "perception.mode=thesis"], "contradicts"),
        (["--undistort"], "--undistort needs --camera-info"),
    ],
)
def test_bad_perception_options_exit_2_with_one_line(folder, tmp_path, capsys, extra, message):
    out = tmp_path / "out"
    assert run([str(folder), "--fps", "10", "--out", str(out), "--no-progress", *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert message in err
    assert not (out / "taus.csv").exists()


FX_PX, K1 = 200.0, -0.24  # a strong barrel lens, as the real indoor sequence's (k1 ~ -0.24)


def _distort(image: np.ndarray) -> np.ndarray:
    # The distorted image at pixel q shows the ideal image at undistort(q): remap with the
    # undistorted position of every distorted pixel (OpenCV's own radial model).
    k = np.array([[FX_PX, 0, (W - 1) / 2], [0, FX_PX, (H - 1) / 2], [0, 0, 1]])
    grid = np.stack(np.meshgrid(np.arange(W), np.arange(H)), axis=-1).reshape(-1, 1, 2)
    ideal = cv2.undistortPoints(grid.astype(np.float64), k, np.array([K1, 0, 0, 0]), P=k)
    maps = ideal.reshape(H, W, 2).astype(np.float32)
    return cv2.remap(image, maps[..., 0], maps[..., 1], cv2.INTER_LINEAR)


def test_camera_info_undistorts_a_barrel_lens(tmp_path):
    # Zoom by s per frame about the principal point: every ideal feature has
    # tau = s dt / (s - 1) = 1.03 * 0.1 / 0.03 = 3.433 s (the test above). Radial distortion
    # p_d = p (1 + k1 r^2) moves a feature at p_d' = p' (1 + 3 k1 r^2), so the distorted tau is
    # tau (1 + k1 r^2) / (1 + 3 k1 r^2): about 20 % too long in the outer regions at k1 = -0.24.
    folder = tmp_path / "barrel"
    folder.mkdir()
    for index, frame in enumerate(frames()):
        cv2.imwrite(str(folder / f"frame_{index:04d}.png"), _distort(frame))
    info = tmp_path / "camera.yaml"
    info.write_text(
        f"image_width: {W}\nimage_height: {H}\n"
        f"camera_matrix: {{rows: 3, cols: 3, data: [{FX_PX}, 0, {(W - 1) / 2}, 0, {FX_PX}, "
        f"{(H - 1) / 2}, 0, 0, 1]}}\n"
        f"distortion_coefficients: {{rows: 1, cols: 5, data: [{K1}, 0, 0, 0, 0]}}\n",
        encoding="utf-8",
    )
    base = [str(folder), "--fps", "10", "--no-progress", "--mode", "thesis"]
    assert run([*base, "--out", str(tmp_path / "raw"), "--camera-info", str(info)]) == 0
    assert (
        run([*base, "--out", str(tmp_path / "ud"), "--camera-info", str(info), "--undistort"]) == 0
    )

    def far_taus(out: str) -> np.ndarray:
        _, rows = read_csv(tmp_path / out / "taus.csv")
        return np.array([float(r[f"tau_{n}_s"]) for r in rows for n in ("far_left", "far_right")])

    raw, undistorted = far_taus("raw"), far_taus("ud")
    assert np.all(np.abs(raw / 3.4333 - 1) > 0.08)
    assert undistorted == pytest.approx(3.4333, rel=0.03)
