"""Without rerun-sdk: a run needs none, and a viewer flag says in one line how to get it."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

import pytest

from taunav.cli import main
from taunav.commands import replay
from taunav.viewer import INSTALL_HINT, ViewerError, require_rerun

if TYPE_CHECKING:
    from pathlib import Path

LOW = ["--set", "camera.width_px=188", "--set", "camera.height_px=120",
       "--set", "camera.rate_hz=30", "--set", "sim.time_limit_s=1"]  # fmt: skip


@pytest.fixture
def no_rerun(monkeypatch: pytest.MonkeyPatch) -> None:
    """``import rerun`` fails as if rerun-sdk were not installed."""
    for name in list(sys.modules):
        if name == "rerun" or name.startswith(("rerun.", "taunav.viewer.rerun_log")):
            monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "rerun", None)  # None in sys.modules: ImportError


@pytest.mark.usefixtures("no_rerun")
def test_require_rerun_names_the_flag_and_the_extra() -> None:
    with pytest.raises(ViewerError) as error:
        require_rerun("--viewer-out")
    assert str(error.value) == f"--viewer-out needs rerun-sdk: {INSTALL_HINT}"
    assert INSTALL_HINT == "pip install 'taunav[viewer]'"


@pytest.mark.usefixtures("no_rerun")
@pytest.mark.parametrize(
    ("flags", "flag"),
    [(["--viewer"], "--viewer"), (["--viewer-out", "r.rrd"], "--viewer-out"),
     (["--viewer", "--viewer-out", "r.rrd"], "--viewer")],
)  # fmt: skip
def test_run_without_rerun_exits_2_with_one_line(
    flags: list[str],
    flag: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["run", "corridor", "--out", "o", *LOW, *flags]) == 2
    err = capsys.readouterr().err
    assert err == f"taunav run: error: {flag} needs rerun-sdk: pip install 'taunav[viewer]'\n"
    assert list(tmp_path.iterdir()) == []  # refused before the run


@pytest.mark.usefixtures("no_rerun")
def test_replay_without_rerun_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    parser = argparse.ArgumentParser()
    replay.add_arguments(parser)
    args = parser.parse_args(["missing.mcap", "--out", str(tmp_path / "o"), "--viewer"])
    assert replay.main(args) == 2
    err = capsys.readouterr().err
    assert err == "taunav replay: error: --viewer needs rerun-sdk: pip install 'taunav[viewer]'\n"


@pytest.mark.usefixtures("no_rerun")
def test_a_run_without_viewer_flags_needs_no_rerun(tmp_path: Path) -> None:
    assert main(["run", "corridor", "--no-video", "--out", str(tmp_path / "o"), *LOW]) == 0
    assert sys.modules["rerun"] is None  # never imported


def test_an_old_rerun_sdk_is_named_with_the_version_to_get(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("rerun.__version__", "0.20.3")
    with pytest.raises(ViewerError) as error:
        require_rerun("--viewer")
    assert str(error.value) == (
        "--viewer needs rerun-sdk >= 0.46, found 0.20.3: pip install -U 'rerun-sdk>=0.46'"
    )
