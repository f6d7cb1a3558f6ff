"""``taunav sweep``: both command forms, exit codes, Ray, and kill-then-resume in a subprocess."""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
from typing import TYPE_CHECKING

import pytest
import yaml

from taunav.commands import sweep
from taunav.experiments.sweep.results import RESULTS_JSONL, ResultsLog, read_results

if TYPE_CHECKING:
    from pathlib import Path

TINY = {"camera.width_px": 188, "camera.height_px": 120, "camera.rate_hz": 30,
        "sim.time_limit_s": 3}  # fmt: skip
WALL_COLUMNS = ("wall_time_s", "task_wall_s")
#: Runs the command in a fresh interpreter, as ``taunav sweep`` would once wired into cli.py.
RUNNER = (
    "import argparse, sys\n"
    "from taunav.commands import sweep\n"
    "parser = argparse.ArgumentParser()\n"
    "sweep.add_arguments(parser)\n"
    "sys.exit(sweep.main(parser.parse_args(sys.argv[1:])))\n"
)


def run(argv: list[str]) -> int:
    parser = argparse.ArgumentParser()
    sweep.add_arguments(parser)
    return sweep.main(parser.parse_args(argv))


def write_spec(folder: Path, **changes: object) -> Path:
    data = {"worlds": ["corridor"], "seeds": 2, "config": TINY,
            "grid": {"spa.alpha_s": [0.3, 0.4]}, **changes}  # fmt: skip
    path = folder / "spec.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def episode_columns(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in WALL_COLUMNS} for r in rows]


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("local")
    spec = write_spec(folder)
    out = folder / "out"
    code = run([str(spec), "--out", str(out), "--no-progress"])
    return code, spec, out


def test_runs_a_spec_and_writes_both_tables(local_run, capsys) -> None:
    code, _, out = local_run
    assert code == 0
    for name in ("results.csv", "results.parquet", "results.jsonl", "sweep.json"):
        assert (out / name).is_file()
    rows = read_results(out / "results.csv")
    assert len(rows) == 4
    assert {"world", "seed", "spa.alpha_s", "success", "centreline_rms_m"} <= set(rows[0])


def test_prints_a_summary_table(tmp_path: Path, capsys) -> None:
    spec = write_spec(tmp_path, seeds=1, grid={"spa.alpha_s": [0.4]})
    assert run([str(spec), "--out", str(tmp_path / "o"), "--no-progress"]) == 0
    captured = capsys.readouterr()
    header = captured.out.splitlines()[0].split()
    assert header[:3] == ["world", "spa.alpha_s", "runs"]
    assert "corridor" in captured.out.splitlines()[2]
    assert "1 episodes in" in captured.err


def test_ray_gives_the_same_results_as_the_local_run(local_run, tmp_path: Path) -> None:
    ray = pytest.importorskip("ray", reason="Ray is an optional extra: pip install 'taunav[ray]'")
    _, spec, local_out = local_run
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        assert ray.cluster_resources().get("CPU") == 2
        out = tmp_path / "ray"
        assert run([str(spec), "--out", str(out), "--ray", "--no-progress"]) == 0
        assert ray.is_initialized()  # an instance the caller started is left running
    finally:
        ray.shutdown()
    local = read_results(local_out / "results.jsonl")
    remote = read_results(out / "results.jsonl")
    assert sorted(r["task_key"] for r in remote) == sorted(r["task_key"] for r in local)
    # same seeds, same metrics: tables are in task order whatever order episodes finished in
    assert episode_columns(read_results(out / "results.csv")) == episode_columns(
        read_results(local_out / "results.csv")
    )


def test_kill_midway_then_resume_loses_and_duplicates_nothing(local_run, tmp_path: Path) -> None:
    _, _, local_out = local_run
    spec = write_spec(tmp_path, seeds=3)  # 6 episodes
    out = tmp_path / "out"
    argv = [sys.executable, "-c", RUNNER, str(spec), "--out", str(out), "--no-progress"]
    log = out / RESULTS_JSONL
    process = subprocess.Popen(argv, start_new_session=True, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and process.poll() is None:
            if log.exists() and len(ResultsLog(log).read()) >= 2:
                break
            time.sleep(0.05)
        assert process.poll() is None, "the sweep finished before it could be killed"
        os.killpg(process.pid, signal.SIGKILL)  # a crash: no chance to clean up
    finally:
        process.wait(timeout=30)
        assert process.stderr is not None
        process.stderr.close()
    done = [r["task_key"] for r in ResultsLog(log).read()]
    assert 2 <= len(done) < 6
    resumed = subprocess.run(
        [*argv, "--resume"], capture_output=True, text=True, timeout=300, check=False
    )
    assert resumed.returncode == 0, resumed.stderr
    assert f"({len(done)} done before, 6 of 6 now)" in resumed.stderr
    keys = [r["task_key"] for r in ResultsLog(log).read()]
    assert len(keys) == len(set(keys)) == 6
    assert keys[: len(done)] == done
    rows = read_results(out / "results.csv")
    assert [(r["spa.alpha_s"], r["seed"]) for r in rows] == [
        (a, s) for a in (0.3, 0.4) for s in (0, 1, 2)
    ]
    # seeds 0 and 1 are the local run's tasks: the same episodes, killed or not
    first_run = {r["task_key"]: r for r in episode_columns(read_results(local_out / "results.csv"))}
    for row in episode_columns(rows):
        if row["task_key"] in first_run:
            assert row == first_run[row["task_key"]]


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["{spec}"], "--out DIR is required"),
        (["{spec}", "--out", "{out}", "--jobs", "0"], "--jobs: expected an integer >= 1"),
        (["{spec}", "--out", "{out}", "--x", "laws.kf"], "--x is an option of 'taunav sweep plot'"),
        (["{spec}", "extra", "--out", "{out}"], "unexpected argument 'extra'"),
        (["{missing}", "--out", "{out}"], "cannot read the sweep spec"),
        (["{spec}", "--out", "{out}", "--set", "spa.alpah_s=1"], "did you mean 'spa.alpha_s'"),
        (["{spec}", "--out", "{out}", "--ray", "127.0.0.1:{port}"], "cannot reach a Ray cluster"),
        (["plot"], "plot needs RESULTS"),
        (["plot", "{out}", "--jobs", "2"], "--jobs is an option of running a sweep"),
        (["plot", "{missing}"], "no such results file"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(tmp_path: Path, capsys, argv, match) -> None:
    import socket  # noqa: PLC0415

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    values = {"spec": str(write_spec(tmp_path)), "out": str(tmp_path / "out"),
              "missing": str(tmp_path / "missing.yaml"), "port": str(port)}  # fmt: skip
    start = time.monotonic()
    assert run([a.format(**values) for a in argv]) == 2
    assert time.monotonic() - start < 30
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith("taunav sweep: error: ")
    assert match in err


def test_a_bad_grid_value_names_the_key(tmp_path: Path, capsys) -> None:
    spec = write_spec(tmp_path, grid={"robot.speed_mps": [0.5, "fast"]})
    assert run([str(spec), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "grid.robot.speed_mps[1]" in err
    assert "'fast'" in err


def test_resume_of_another_spec_is_refused(local_run, tmp_path: Path, capsys) -> None:
    _, _, out = local_run
    other = write_spec(tmp_path, seeds=5)
    assert run([str(other), "--out", str(out), "--resume", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "--resume refused" in err
    assert "seeds" in err


def test_plot_draws_lines_and_heatmaps(local_run, tmp_path: Path, capsys) -> None:
    _, _, out = local_run
    assert run(["plot", str(out / "results.csv")]) == 0
    png = out / "sweep.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {png}" in capsys.readouterr().out
    heat = tmp_path / "heat.png"
    code = run(["plot", str(out), "--x", "spa.alpha_s", "--y", "seed", "--out", str(heat),
                "--metric", "centreline_crossings"])  # fmt: skip
    assert code == 0
    assert heat.stat().st_size > 1000
    assert run(["plot", str(out), "--x", "laws.kf"]) == 2
    assert "'laws.kf' is not a column" in capsys.readouterr().err


def test_an_out_that_is_a_file_is_one_line(tmp_path: Path, capsys) -> None:
    spec = write_spec(tmp_path, seeds=1)
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    assert run([str(spec), "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "file" in err
