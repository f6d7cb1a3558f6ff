"""``taunav worlds``: listing the bundled worlds and importing a Gazebo world file."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest
import yaml

from taunav.commands import worlds
from taunav.sim.world import bundled_world_ids, load_world

GAZEBO = Path(__file__).resolve().parent.parent / "data" / "gazebo-worlds"


def run(argv: list[str]) -> int:
    parser = argparse.ArgumentParser()
    worlds.add_arguments(parser)
    return worlds.main(parser.parse_args(argv))


def test_lists_every_bundled_world(capsys) -> None:
    assert run([]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in out] == list(bundled_world_ids())
    line = next(line for line in out if line.startswith("l-turn "))
    assert "fig. 8.8" in line


def test_import_writes_loadable_yaml(tmp_path: Path, capsys) -> None:
    out = tmp_path / "sub" / "corridor.yaml"
    assert run(["--import", str(GAZEBO / "corridor.world"), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "wrote" in captured.out
    assert "2 walls" in captured.out
    assert captured.err == ""  # corridor.world has nothing to approximate
    world = load_world(out)
    assert len(world.walls) == 2
    text = out.read_text()
    assert text.startswith("# Imported from the Gazebo world corridor.world")
    assert yaml.safe_load(text)["name"] == "corridor"
    assert [p.name for p in out.parent.iterdir()] == ["corridor.yaml"]  # no temporary left


def test_import_reports_approximations_on_stderr(tmp_path: Path, capsys) -> None:
    out = tmp_path / "bridge.yaml"
    code = run(
        ["--import", str(GAZEBO / "bridge_tree.world"), "--out", str(out), "--start", "7,-8.5,90"]
    )
    assert code == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 13
    assert all(line.startswith("taunav worlds: warning: ") for line in err)
    world = load_world(out)
    assert (world.start.x_m, world.start.y_m) == (7.0, -8.5)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--out", "x.yaml"], "--out needs --import"),
        (["--import", "x.world"], "--import needs --out"),
        (["--name", "n"], "--name and --start need --import"),
        (["--import", "missing.world", "--out", "x.yaml"], "missing.world: no such SDF"),
        (["--import", "x.world", "--out", "x.txt"], "--out: expected a .yaml file"),
        (["--import", "x.world", "--out", "x.yaml", "--start", "1,2"], "--start: expected"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(capsys, argv: list[str], message: str) -> None:
    assert run(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("taunav worlds: error: ")
    assert message in lines[0]
    assert captured.out == ""


def test_bad_world_file_exit_2(tmp_path: Path, capsys) -> None:
    bad = tmp_path / "bad.world"
    bad.write_text("<sdf><world><model name='m'><pose>1 2</pose></model></world></sdf>")
    out = tmp_path / "bad.yaml"
    assert run(["--import", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1
    assert "model 'm' <pose>: expected 6 finite numbers" in err[0]
    assert not out.exists()
