"""Smoke test of examples/gym/bc_vs_tau.py at a tiny size."""

from __future__ import annotations

import importlib.util
import json
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

if TYPE_CHECKING:
    from types import ModuleType

pytest.importorskip("sklearn", reason="the examples extra: pip install -e '.[examples]'")

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "gym" / "bc_vs_tau.py"


def _load_example() -> ModuleType:
    spec = importlib.util.spec_from_file_location("bc_vs_tau", EXAMPLE)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses resolve their module by name
    try:
        spec.loader.exec_module(module)
    finally:
        del sys.modules[spec.name]
    return module


def test_bc_vs_tau_smoke(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    example = _load_example()
    # 120 x 76 is about the smallest image the tracker still follows the lab corridor at.
    argv = ["--worlds", "lab-corridor", "--train-seeds", "2", "--test-seeds", "1",
            "--width", "120", "--height", "76", "--out", str(tmp_path)]  # fmt: skip
    assert example.main(argv) == 0
    results = json.loads((tmp_path / "results.json").read_text(encoding="utf-8"))
    rows = results["rows"]
    assert [row["policy"] for row in rows] == ["tau", "bc-mlp"]
    for row in rows:
        assert row["world"] == "lab-corridor"
        assert row["episodes"] == 1
        for key in ("success_rate", "collisions", "mean_time_s", "mean_path_length_m", "mean_spl"):
            assert math.isfinite(row[key]), key
    assert results["training_pairs"] > 0
    assert results["test_seeds"] == [1000]
    assert "| lab-corridor | bc-mlp |" in (tmp_path / "results.md").read_text(encoding="utf-8")
    assert "bc-mlp" in capsys.readouterr().out
