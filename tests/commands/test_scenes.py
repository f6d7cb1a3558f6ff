"""``taunav scenes``: a short corridor run at 188 x 120, JSON without NaN, PNGs, exit 2."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

from taunav.cli import main as cli_main

if TYPE_CHECKING:
    from pathlib import Path

    import pytest

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
SMALL = ["--set", "camera.width_px=188", "--set", "camera.height_px=120"]


def test_short_corridor(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    # 5 s of the straight corridor: a sense + act cycle is 0.65 s, so about 7 perceive steps,
    # all in the middle of a 3.7 m corridor with its end 17 m ahead: truth corridor.
    args = ["scenes", "corridor", "--out", str(out), "--profile", "ideal", *SMALL,
            "--set", "sim.time_limit_s=5"]  # fmt: skip
    assert cli_main(args) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["profile"] == "ideal"
    assert summary["worlds"] == 1
    document = json.loads((out / "scenes.json").read_text(), parse_constant=lambda c: 1 / 0)
    run = document["profiles"]["ideal"]["worlds"]["corridor"]
    steps = run["perceive_steps"]
    assert 5 <= len(steps) == run["steps"] == summary["steps"] <= 9
    assert {s["truth"] for s in steps} == {"corridor"}
    table = run["confusion_classified"]
    assert sum(table["corridor"].values()) == len(steps)
    # The classifier's decision and the counts agree step by step.
    assert table["corridor"]["corridor"] == sum(s["classified"] == "corridor" for s in steps)
    assert run["macro_recall_classified"] == table["corridor"]["corridor"] / len(steps)
    assert run["events"] == []
    keys = {s["key"] for s in document["profiles"]["ideal"]["sweep"]}
    assert keys == set(summary["suggested"]) >= {"turn_centre_tau_s", "obstacle_centre_tau_s"}
    for name in ("confusion_ideal.png", "sweep_ideal.png"):
        assert (out / name).read_bytes()[:8] == PNG_MAGIC


def test_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = str(tmp_path / "out")
    assert cli_main(["scenes", "corridr", "--out", out]) == 2
    assert "did you mean 'corridor'" in capsys.readouterr().err
    assert cli_main(["scenes", "corridor", "--out", out, "--profile", "indor"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "did you mean 'indoor'" in err
    assert cli_main(["scenes", "corridor", "--out", out, "--set", "scene.turn_centr_tau_s=1"]) == 2
