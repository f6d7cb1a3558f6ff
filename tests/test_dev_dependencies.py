"""Every optional dependency that the dev extra declares imports, so no test of it can skip.

Tests of optional features skip when their package is missing (a user may install taunav
without it). Whoever runs the tests has the dev extra (pytest is only in it), which declares
them all: a broken or missing install must fail the run instead of passing as a skip.
"""

from __future__ import annotations

import importlib
import re
import tomllib
from pathlib import Path

import pytest

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"

#: Distribution name -> module to import (where they differ).
MODULES = {"rerun-sdk": "rerun", "scikit-learn": "sklearn", "import-linter": "importlinter"}

#: Dev tools that are commands, not imported by any test.
TOOLS = {"pytest", "pytest-xdist", "ruff", "mypy", "types-PyYAML", "types-tqdm", "scipy-stubs"}


def _dev_requirements() -> list[str]:
    data = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))
    names = [re.split(r"[<>=!~;\[ ]", req, maxsplit=1)[0] for req in
             data["project"]["optional-dependencies"]["dev"]]  # fmt: skip
    return [name for name in names if name not in TOOLS]


@pytest.mark.parametrize("name", _dev_requirements())
def test_declared_dev_dependency_imports(name: str) -> None:
    module = MODULES.get(name, name.replace("-", "_"))
    importlib.import_module(module)  # ImportError fails the run: no silent skip in CI
