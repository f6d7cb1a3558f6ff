"""``taunav reproduce``: runs, lists, and refuses an unknown id or an --out that is a file."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from taunav.commands import reproduce as command

if TYPE_CHECKING:
    from pathlib import Path

    import pytest


def _run_cli(argv: list[str]) -> int:
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    return command.main(parser.parse_args(argv))


def test_cli_runs_and_lists(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert _run_cli(["figA.4", "--fast", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "figA.4.png").exists()
    assert (tmp_path / "REPORT.md").exists()
    assert "figA.4" in capsys.readouterr().out
    assert _run_cli(["--list"]) == 0
    listing = capsys.readouterr().out
    assert "fig6.6" in listing
    assert "claims" in listing


def test_cli_unknown_id_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _run_cli(["fig6.4", "fig99", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "fig99" in err
    assert "valid ids: all, claims, fig6.4" in err
    assert not (tmp_path / "REPORT.md").exists()


def test_cli_out_is_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "file"
    target.write_text("x")
    assert _run_cli(["figA.4", "--out", str(target)]) == 2
    assert "not a directory" in capsys.readouterr().err
