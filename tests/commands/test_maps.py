"""``taunav maps``: an image folder and a short world run, JSON without NaN, exit 2 on bad input."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import cv2
import numpy as np

from taunav.cli import main as cli_main

from ..perception.synth import texture, zoom

if TYPE_CHECKING:
    from pathlib import Path

    import pytest

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def images(folder: Path) -> Path:
    folder.mkdir()
    base = texture(np.random.default_rng(5), width_px=320, height_px=240)
    for k in range(5):
        cv2.imwrite(str(folder / f"{k:03d}.png"), zoom(base, 1.03**k))
    return folder


def test_image_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    source = images(tmp_path / "frames")
    out = tmp_path / "out"
    assert cli_main(["maps", str(source), "--out", str(out), "--fps", "30", "--layout",
                     "eight"]) == 0  # fmt: skip
    summary = json.loads(capsys.readouterr().out)
    assert summary["frames"] == 4  # 5 images, 4 frame pairs
    document = json.loads((out / "maps.json").read_text(), parse_constant=lambda c: 1 / 0)
    result = document["maps"][0]
    assert result["layout"] == "eight"
    assert len(result["regions"]) == 8
    # A zoom about the image centre: flow points outwards, so the far-left mean vx is < 0.
    far_left = result["regions"][0]
    assert far_left["flow_vector_pxps"][0] < 0.0
    for name in ("regions.png", "heatmap.png", "keypoints.png", "histogram.png"):
        assert (out / name).read_bytes().startswith(PNG_MAGIC), name


def test_world_run_collects_sense_phases(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                         ) -> None:  # fmt: skip
    out = tmp_path / "out"
    argv = ["maps", "corridor", "--out", str(out), "--no-plots", "--set", "camera.width_px=188",
            "--set", "camera.height_px=120", "--set", "sim.time_limit_s=3"]  # fmt: skip
    assert cli_main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    document = json.loads((out / "maps.json").read_text())
    notes = document["notes"]
    # Only sense-phase frames count: fewer flow fields than frames of the run.
    assert 0 < summary["frames"] == notes["sense_frames_with_flow"] < notes["frames"]
    assert summary["files"] == ["maps.json"]


def test_usage_errors_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli_main(["maps", str(tmp_path / "missing"), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "not a bundled world id, and no such file or folder" in err[0]
    source = images(tmp_path / "frames")
    assert cli_main(["maps", str(source), "--out", str(tmp_path / "o")]) == 2  # no --fps
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
