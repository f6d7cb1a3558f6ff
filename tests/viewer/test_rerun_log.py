"""The Rerun viewer: what ``--viewer-out`` records of a run and a replay, and that it only looks."""

from __future__ import annotations

import argparse
import json
import math
from collections import Counter
from typing import TYPE_CHECKING, Any

import numpy as np
import pyarrow as pa
import pytest
import rerun as rr

import taunav.sim
from taunav.cli import main
from taunav.commands import replay
from taunav.control.scene import Scene
from taunav.control.spa import ControlOutput, Phase
from taunav.io.bags import BagSample, write_ros2_bag
from taunav.perception.roi import RoiLayout
from taunav.sim.camera import CameraConfig
from taunav.types import REGION_NAMES, Command, FlowField, RoiTaus
from taunav.viewer import (
    ENTITY_PATHS,
    ObservedFrame,
    RerunLogger,
    ViewerError,
    open_rerun,
    rerun_log,
)

if TYPE_CHECKING:
    from pathlib import Path

LOW = ["--set", "camera.width_px=188", "--set", "camera.height_px=120",
       "--set", "sim.time_limit_s=3"]  # fmt: skip

CAMERA = ("image", "flow", "regions")
COMMAND = ("speed", "yaw_rate", "mode", "phase", "events")
TAUS = tuple(f"tau_{name}" for name in REGION_NAMES)
FLOOR_PLAN = ("walls", "trajectory", "robot", "goal", "centreline")


class Recording:
    """What an .rrd holds: per entity, its temporal rows, their frame indices, static rows."""

    def __init__(self, path: Path) -> None:
        reader = rr.chunk.RrdReader(path)
        self.blueprints = len(reader.blueprints())
        self.rows: Counter[str] = Counter()
        self.static: set[str] = set()
        self.frames: dict[str, list[int]] = {}
        self.batches: dict[str, list[pa.RecordBatch]] = {}
        self.timelines: dict[str, pa.DataType] = {}
        for chunk in reader.stream():
            path_ = chunk.entity_path.lstrip("/")
            batch = chunk.to_record_batch()
            self.batches.setdefault(path_, []).append(batch)
            if chunk.is_static:
                self.static.add(path_)
                continue
            self.rows[path_] += chunk.num_rows
            self.frames.setdefault(path_, []).extend(batch.column("frame").to_pylist())
            for name in chunk.timeline_names:
                self.timelines[name] = batch.schema.field(name).type

    def column(self, entity: str, suffix: str) -> list[Any]:
        """Every value of the component column ending in ``suffix``, in logging order."""
        values: list[Any] = []
        for batch in self.batches[entity]:
            names = [n for n in batch.schema.names if n.endswith(suffix)]
            values += batch.column(names[0]).to_pylist() if names else []
        return values


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """lab-corridor, 3 s at 188 x 120, without and with ``--viewer-out``."""
    folder = tmp_path_factory.mktemp("runs")
    rrd = folder / "rec" / "run.rrd"  # the folder does not exist yet
    common = ["run", "lab-corridor", "--no-video", *LOW]
    assert main([*common, "--out", str(folder / "plain")]) == 0
    assert main([*common, "--out", str(folder / "viewer"), "--viewer-out", str(rrd)]) == 0
    return {"plain": folder / "plain", "viewer": folder / "viewer", "rrd": rrd}


def test_run_records_every_entity_once_per_frame(runs: dict[str, Path]) -> None:
    rrd = runs["rrd"]
    assert rrd.stat().st_size > 0
    assert sorted(p.name for p in rrd.parent.iterdir()) == ["run.rrd"]  # no leftover .part
    recording = Recording(rrd)
    assert recording.blueprints == 1
    frames = json.loads((runs["viewer"] / "metrics.json").read_text())["frames"]
    for key in (*CAMERA, *COMMAND, *TAUS, "robot", "trajectory"):
        assert recording.rows[ENTITY_PATHS[key]] > 0, key
    for key in ("walls", "goal", "centreline", "speed", "yaw_rate"):
        assert ENTITY_PATHS[key] in recording.static, key
    # One command and one pose per frame, on the frame timeline 0, 1, ..., frames - 1.
    for key in ("speed", "yaw_rate", "robot"):
        assert recording.frames[ENTITY_PATHS[key]] == list(range(frames)), key
    assert recording.rows[ENTITY_PATHS["trajectory"]] == frames - 1
    # Images (with their arrows) only on the frames the simulator rendered; the boxes with the
    # first image and then when a label changes (after a perceive step).
    images = recording.frames[ENTITY_PATHS["image"]]
    assert 0 < len(images) < frames
    assert recording.frames[ENTITY_PATHS["flow"]] == images
    regions = recording.frames[ENTITY_PATHS["regions"]]
    assert regions[0] == images[0]
    assert set(regions) <= set(images)
    perceived = set().union(*(recording.frames.get(ENTITY_PATHS[key], []) for key in TAUS))
    assert 1 < len(regions) <= 1 + len(perceived)
    assert set(recording.timelines) == {"frame", "sim_time"}
    assert pa.types.is_duration(recording.timelines["sim_time"])


def test_run_records_what_trajectory_csv_says(runs: dict[str, Path]) -> None:
    recording = Recording(runs["rrd"])
    rows = (runs["viewer"] / "trajectory.csv").read_text().splitlines()
    header = rows[0].split(",")
    table = [dict(zip(header, row.split(","), strict=True)) for row in rows[1:]]
    speeds = recording.column(ENTITY_PATHS["speed"], "scalars")
    assert [v[0] for v in speeds] == pytest.approx([float(r["speed_mps"]) for r in table], abs=1e-4)
    origins = recording.column(ENTITY_PATHS["robot"], "origins")
    expected = [[float(r["x_m"]), float(r["y_m"])] for r in table]
    np.testing.assert_allclose([o[0] for o in origins], expected, atol=1e-5)
    modes = [s[0] for s in recording.column(ENTITY_PATHS["mode"], "state")]
    changes = [
        m for i, m in enumerate(r["mode"] for r in table) if i == 0 or m != table[i - 1]["mode"]
    ]
    assert modes == changes


def test_viewer_does_not_change_the_run(runs: dict[str, Path]) -> None:
    plain = json.loads((runs["plain"] / "metrics.json").read_text())
    viewed = json.loads((runs["viewer"] / "metrics.json").read_text())
    plain.pop("wall_time_s")
    viewed.pop("wall_time_s")
    assert viewed == plain
    for name in ("trajectory.csv", "config.json"):
        assert (runs["viewer"] / name).read_bytes() == (runs["plain"] / name).read_bytes()


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The corridor driven straight at 0.5 m/s, 188 x 120 at 30 Hz, 1.5 s."""
    env = taunav.sim.make("corridor", camera=CameraConfig(width_px=188, height_px=120, rate_hz=30))
    obs, info = env.reset(seed=0)
    samples = []
    for _ in range(45):
        samples.append(BagSample(info["stamp_s"], obs, pose=info["pose"], command=(0.5, 0.0)))
        obs, _, _, info = env.step((0.5, 0.0))
    path = tmp_path_factory.mktemp("bags") / "run.mcap"
    write_ros2_bag(path, samples)
    return path


def run_replay(*argv: str) -> int:
    parser = argparse.ArgumentParser()
    replay.add_arguments(parser)
    return replay.main(parser.parse_args(list(argv)))


def test_replay_records_the_entities(bag: Path, tmp_path: Path) -> None:
    rrd = tmp_path / "replay.rrd"
    out = tmp_path / "out"
    assert run_replay(str(bag), "--out", str(out), "--no-plot", "--viewer-out", str(rrd)) == 0
    recording = Recording(rrd)
    taus_csv = (out / "taus.csv").read_text().splitlines()[1:]
    frames = [int(row.split(",")[0]) for row in taus_csv]
    for key in (*CAMERA, "speed", "yaw_rate", "mode", "phase"):
        assert recording.frames[ENTITY_PATHS[key]][0] == frames[0], key
    for key in ("image", "flow", "speed", "yaw_rate"):
        assert recording.frames[ENTITY_PATHS[key]] == frames, key  # every accepted frame
    assert any(recording.rows[ENTITY_PATHS[key]] for key in TAUS)
    assert not [p for p in recording.rows if p.startswith("floor_plan")]
    assert sum(len(v) for v in recording.column(ENTITY_PATHS["flow"], "vectors")) > 0


def test_replay_is_the_same_with_the_viewer(bag: Path, tmp_path: Path) -> None:
    plain, viewed = tmp_path / "plain", tmp_path / "viewed"
    assert run_replay(str(bag), "--out", str(plain), "--no-plot") == 0
    assert run_replay(str(bag), "--out", str(viewed), "--no-plot",
                      "--viewer-out", str(tmp_path / "r.rrd")) == 0  # fmt: skip
    assert (viewed / "taus.csv").read_bytes() == (plain / "taus.csv").read_bytes()


def test_a_failed_run_leaves_no_recording(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rrd = tmp_path / "x.rrd"
    assert (
        main(["run", "no-such-world", "--viewer-out", str(rrd), "--out", str(tmp_path / "o")]) == 2
    )
    assert "not a bundled world" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--viewer-out", "x.txt"], "--viewer-out x.txt: expected a file name ending in .rrd"),
        (["--viewer"], "--viewer: no display"),
    ],
)
def test_bad_viewer_options_exit_2_with_one_line(
    argv: list[str],
    expected: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr("sys.platform", "linux")
    assert main(["run", "corridor", "--out", "o", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("taunav run: error: ")
    assert expected in err
    assert len(err.splitlines()) == 1
    assert list(tmp_path.iterdir()) == []  # refused before the run


def _frame(index: int, stamp_s: float, *, taus: RoiTaus | None, mode: Scene) -> ObservedFrame:
    flow = FlowField(
        width_px=40, height_px=20, dt_s=0.1, x_px=[10.0, 20.0, math.nan], y_px=[5.0, 6.0, 1.0],
        vx_pxps=[10.0, -20.0, 0.0], vy_pxps=[0.0, 10.0, 0.0], stamp_s=stamp_s,
    )  # fmt: skip
    step = ControlOutput(command=Command(0.5, 0.1), phase=Phase.SENSE, mode=mode, roi_taus=taus)
    image = np.zeros((20, 40), dtype=np.uint8)
    return ObservedFrame(index=index, stamp_s=stamp_s, image=image, flow=flow, step=step,
                         command=step.command)  # fmt: skip


def test_logger_logs_structured_values(tmp_path: Path) -> None:
    """Arrows from the previous to the current position (+0.5 px), labelled boxes, skipped NaNs."""
    rrd = tmp_path / "unit.rrd"
    taus = RoiTaus(far_left=1.25, left=2.0, centre=math.nan, right=3.0, far_right=4.0)
    with open_rerun(spawn=False, save_path=rrd, recording_name="unit", floor_plan=False,
                    jpeg_quality=None) as logger:  # fmt: skip
        logger.start(layout=RoiLayout.reference(), world=None)
        logger.frame(_frame(0, 1.7e9, taus=None, mode=Scene.LOST))
        logger.frame(_frame(1, 1.7e9 + 0.1, taus=taus, mode=Scene.CORRIDOR))
        assert logger.frames == 2
    recording = Recording(rrd)
    assert pa.types.is_timestamp(recording.timelines["sim_time"])  # wall-clock stamps
    origins = recording.column(ENTITY_PATHS["flow"], "origins")[0]
    vectors = recording.column(ENTITY_PATHS["flow"], "vectors")[0]
    np.testing.assert_allclose(vectors, [[1.0, 0.0], [-2.0, 1.0]])  # the NaN feature: dropped
    np.testing.assert_allclose(origins, [[9.5, 5.5], [22.5, 5.5]])
    labels = recording.column(ENTITY_PATHS["regions"], "labels")
    assert labels[0] == [f"{name} --" for name in REGION_NAMES]
    assert labels[1] == ["far_left 1.2 s", "left 2.0 s", "centre --", "right 3.0 s",
                         "far_right 4.0 s"]  # fmt: skip
    assert recording.rows[ENTITY_PATHS["tau_centre"]] == 0  # NaN: no point
    assert recording.column(ENTITY_PATHS["tau_far_left"], "scalars") == [[1.25]]
    assert [s[0] for s in recording.column(ENTITY_PATHS["mode"], "state")] == ["lost", "corridor"]
    events = recording.column(ENTITY_PATHS["events"], "text")
    assert events[-1] == ["1700000000.10 s: lost -> corridor"]
    image_format = recording.column(ENTITY_PATHS["image"], "format")[0][0]
    assert (image_format["width"], image_format["height"]) == (40, 20)


def test_logger_rejects_a_bad_jpeg_quality() -> None:
    recording = rr.RecordingStream("taunav-test")  # buffered: nothing leaves the process
    for quality in (0, 101, True):
        with pytest.raises(ViewerError, match="jpeg_quality"):
            RerunLogger(recording, jpeg_quality=quality)


def test_a_viewer_that_cannot_start_exits_2_with_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def no_viewer(**_: object) -> None:
        msg = "Failed to find Rerun Viewer executable in PATH.\n\n    You can install ..."
        raise RuntimeError(msg)

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setattr(rr.Viewer, "spawn", no_viewer)
    assert main(["run", "corridor", "--out", "o", "--viewer", "--viewer-out", "r.rrd"]) == 2
    err = capsys.readouterr().err
    assert err == (
        "taunav run: error: --viewer: cannot start the Rerun viewer: "
        "Failed to find Rerun Viewer executable in PATH.\n"
    )
    assert list(tmp_path.iterdir()) == []


def test_logger_can_log_jpegs(tmp_path: Path) -> None:
    rrd = tmp_path / "jpeg.rrd"
    with open_rerun(spawn=False, save_path=rrd, recording_name="jpeg", floor_plan=False,
                    jpeg_quality=80) as logger:  # fmt: skip
        logger.start(layout=RoiLayout.reference(), world=None)
        logger.frame(_frame(0, 0.0, taus=None, mode=Scene.LOST))
    assert Recording(rrd).column(ENTITY_PATHS["image"], "media_type") == [["image/jpeg"]]


def test_a_viewer_already_listening_needs_no_display(monkeypatch: pytest.MonkeyPatch) -> None:
    """E.g. ``ssh -R 9876:127.0.0.1:9876 robot``: the laptop's viewer, seen from the robot."""
    monkeypatch.setattr("sys.platform", "linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(rerun_log, "_viewer_listening", lambda port=9876: port == 9876)
    rerun_log.check_viewer_options(spawn=True, save_path=None)
    monkeypatch.setattr(rerun_log, "_viewer_listening", lambda port=9876: False)
    with pytest.raises(ViewerError, match="no display"):
        rerun_log.check_viewer_options(spawn=True, save_path=None)
