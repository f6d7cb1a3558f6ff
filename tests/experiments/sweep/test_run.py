"""Running sweeps: per-episode rows, local backends, durable appends, resume and its refusals.

Real episodes use a tiny configuration (188x120 at 30 Hz, 3 s) so each takes about a second;
the resume and interruption logic is exercised with a stand-in for the episode runner.
"""

from __future__ import annotations

import json
import math
from typing import TYPE_CHECKING, Any

import pytest

from taunav.errors import ConfigError, InputError
from taunav.experiments.metrics import EpisodeMetrics
from taunav.experiments.sweep import (
    Backend,
    SweepError,
    connect_ray,
    prepare_sweep_dir,
    run_sweep,
)
from taunav.experiments.sweep import run as sweep_run
from taunav.experiments.sweep.parse import sweep_spec_from_dict
from taunav.experiments.sweep.results import RESULTS_JSONL, SWEEP_JSON, read_results

if TYPE_CHECKING:
    from pathlib import Path

    from taunav.experiments.sweep.spec import SweepSpec, SweepTask


TINY = {
    "camera.width_px": 188,
    "camera.height_px": 120,
    "camera.rate_hz": 30,
    "sim.time_limit_s": 3,
}
SPEC = {
    "worlds": ["corridor"],
    "seeds": 2,
    "config": TINY,
    "grid": {"spa.alpha_s": [0.3, 0.4]},
}
#: Columns that measure the machine, not the episode.
WALL_COLUMNS = ("wall_time_s", "task_wall_s")


def _episode_columns(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k not in WALL_COLUMNS} for r in rows]


# ------------------------------------------------------------------------- real episodes


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    spec = sweep_spec_from_dict(SPEC)
    return spec, run_sweep(spec, out, jobs=1, progress=False)


def test_one_row_per_episode_with_every_metric(serial_run) -> None:
    spec, outcome = serial_run
    assert outcome.total == len(outcome.rows) == 4
    assert not outcome.interrupted
    rows = read_results(outcome.csv_path)
    assert [r["seed"] for r in rows] == [0, 1, 0, 1]
    assert [r["spa.alpha_s"] for r in rows] == [0.3, 0.3, 0.4, 0.4]
    assert {r["world"] for r in rows} == {"corridor"}
    metric_names = set(EpisodeMetrics.__dataclass_fields__) - {"world", "seed", "mode_fractions"}
    for row in rows:
        assert metric_names <= set(row)
        assert any(k.startswith("mode_fractions.") for k in row)
        assert row["frames"] == 91  # 3 s at 30 Hz plus the reset frame
        assert row["time_s"] == pytest.approx(3.0)
        assert row["truncated"] is True  # 3 s is far too short to reach the goal
        assert row["task_wall_s"] > 0
        assert row["centreline_crossings"] is not None
    header = outcome.csv_path.read_text().splitlines()[0].split(",")
    assert header[:4] == ["task_key", "world", "seed", "spa.alpha_s"]
    assert read_results(outcome.parquet_path) == rows
    meta = json.loads((outcome.out_dir / SWEEP_JSON).read_text())
    assert meta["spec_hash"] == spec.spec_hash()
    assert meta["tasks"] == 4


def test_a_process_pool_gives_the_same_rows(serial_run, tmp_path: Path) -> None:
    spec, serial = serial_run
    pooled = run_sweep(spec, tmp_path, jobs=2, progress=False)
    assert _episode_columns(list(pooled.rows)) == _episode_columns(list(serial.rows))


def test_a_finished_sweep_resumes_to_nothing(serial_run, tmp_path: Path) -> None:
    spec, serial = serial_run
    again = run_sweep(spec, serial.out_dir, resume=True, progress=False)
    assert again.ran == 0
    assert again.resumed == 4
    assert again.rows == serial.rows


# ------------------------------------------------------------- resume with a stand-in runner


def _spec(**changes: Any) -> SweepSpec:
    data = {"worlds": ["corridor", "l-turn"], "seeds": 3, "grid": {"spa.alpha_s": [0.3, 0.4]}}
    return sweep_spec_from_dict({**data, **changes})


class FakeRunner:
    """Returns a made-up row per task; raises ``fail`` once ``budget`` tasks are done."""

    def __init__(self, *, budget: int = 10**9, fail: type[BaseException] = KeyboardInterrupt):
        self.calls: list[str] = []
        self.budget = budget
        self.fail = fail

    def __call__(self, task: SweepTask, world: Any) -> dict[str, Any]:
        if len(self.calls) >= self.budget:
            raise self.fail("stop")
        self.calls.append(task.key)
        return {"task_key": task.key, **dict(task.columns), "success": True, "collided": False,
                "time_s": 1.0, "centreline_rms_m": 0.1, "mode_fractions": {"corridor": 1.0},
                "world_name": world.name, "task_wall_s": 0.0}  # fmt: skip


def test_interrupted_sweep_keeps_its_rows_and_resumes_without_duplicates(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = _spec()
    first = FakeRunner(budget=5)
    monkeypatch.setattr(sweep_run, "run_sweep_task", first)
    outcome = run_sweep(spec, tmp_path, progress=False)
    assert outcome.interrupted
    assert len(outcome.rows) == 5
    assert len(read_results(tmp_path / "results.csv")) == 5  # tables rebuilt on interrupt
    second = FakeRunner()
    monkeypatch.setattr(sweep_run, "run_sweep_task", second)
    resumed = run_sweep(spec, tmp_path, resume=True, progress=False)
    assert not resumed.interrupted
    assert resumed.resumed == 5
    assert len(second.calls) == 12 - 5
    assert not set(first.calls) & set(second.calls)
    keys = [r["task_key"] for r in read_results(tmp_path / RESULTS_JSONL)]
    assert len(keys) == len(set(keys)) == 12
    assert [r["task_key"] for r in resumed.rows] == [t.key for t in spec.tasks()]


def test_ctrl_c_right_after_a_row_is_written_keeps_that_row(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from taunav.experiments.sweep import results as sweep_results  # noqa: PLC0415

    monkeypatch.setattr(sweep_run, "run_sweep_task", FakeRunner())
    real_fsync, calls = sweep_results.os.fsync, []

    def fsync_then_interrupt(fd: int) -> None:
        real_fsync(fd)
        calls.append(fd)
        if len(calls) == 3:  # the third row is on disk when Ctrl-C arrives
            raise KeyboardInterrupt

    monkeypatch.setattr(sweep_results.os, "fsync", fsync_then_interrupt)
    outcome = run_sweep(_spec(), tmp_path, progress=False)
    monkeypatch.setattr(sweep_results.os, "fsync", real_fsync)
    assert outcome.interrupted
    assert len(outcome.rows) == 3
    assert len(read_results(tmp_path / "results.csv")) == 3


def test_a_failing_episode_names_its_task_and_keeps_the_others(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(sweep_run, "run_sweep_task", FakeRunner(budget=2, fail=ValueError))
    with pytest.raises(SweepError, match=r"world=corridor, seed=2, spa\.alpha_s=0\.3.*ValueError"):
        run_sweep(_spec(), tmp_path, progress=False)
    assert len(read_results(tmp_path / RESULTS_JSONL)) == 2


def test_resume_refuses_results_of_another_spec(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(sweep_run, "run_sweep_task", FakeRunner(budget=3))
    run_sweep(_spec(), tmp_path, progress=False)
    with pytest.raises(InputError, match=r"--resume refused.*different spec \(differs in seeds"):
        run_sweep(_spec(seeds=4), tmp_path, resume=True, progress=False)
    with pytest.raises(InputError, match=r"already holds a sweep \(3 of 12.*--resume"):
        run_sweep(_spec(), tmp_path, progress=False)


def test_resume_refuses_a_log_without_sweep_json_or_with_foreign_rows(tmp_path: Path) -> None:
    (tmp_path / RESULTS_JSONL).write_text('{"task_key": "x"}\n')
    with pytest.raises(InputError, match=r"no sweep\.json"):
        run_sweep(_spec(), tmp_path, resume=True, progress=False)
    spec = _spec()
    meta_dir = tmp_path / "foreign"
    prepare_sweep_dir(meta_dir, spec, spec.tasks(), resume=False)
    (meta_dir / RESULTS_JSONL).write_text('{"task_key": "not-a-task"}\n')
    with pytest.raises(InputError, match="'not-a-task' is not a task of this spec"):
        run_sweep(spec, meta_dir, resume=True, progress=False)


def test_jobs_must_be_positive(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="jobs"):
        run_sweep(_spec(), tmp_path, jobs=0)


def test_ray_missing_gives_the_install_line(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(__import__("sys").modules, "ray", None)
    with pytest.raises(ConfigError, match=r"pip install 'taunav\[ray\]'"):
        connect_ray(None)
    with pytest.raises(ConfigError, match=r"pip install 'taunav\[ray\]'"):
        run_sweep(_spec(), "/nonexistent/never-created", backend=Backend.RAY)


def test_bad_world_p_task_values_never_reach_the_runner() -> None:
    with pytest.raises(ConfigError, match=r"world\.p"):
        sweep_spec_from_dict({**SPEC, "grid": {"world.p": [math.inf]}})
