"""Every optional dependency that the dev extra declares imports, so no test of it can skip.

Tests of optional features skip when their package is missing (a user may install taunav
without it): ``pytest.importorskip("ray")``, or a conftest that collects nothing without
Gymnasium. Whoever runs the tests has the dev extra (pytest is only in it), which declares
them all: a broken or missing install must fail the run instead of passing as a skip. So each
declared package must import, at a version its requirement allows, and every module a test
may skip on must belong to one of them (or be a ROS middleware, which ``make test-ros``
installs and requires in the same way: tests/ros/conftest.py).
"""

from __future__ import annotations

import importlib
import importlib.metadata
import re
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = ROOT / "pyproject.toml"

#: Distribution name -> module to import (where they differ).
MODULES = {"rerun-sdk": "rerun", "scikit-learn": "sklearn", "import-linter": "importlinter"}

#: Dev tools that are commands, not imported by any test.
TOOLS = {"pytest", "pytest-xdist", "ruff", "mypy", "types-PyYAML", "types-tqdm", "scipy-stubs"}

#: Modules a ROS test may skip on: the middlewares, which no pip extra can declare
#: (``make test-ros`` installs them and fails on any skip, TAUNAV_REQUIRE_ROS).
ROS_MODULES = {"rclpy", "rospy", "genpy", "rosbag", "roslaunch", "rosgraph"}

#: How a test skips on a missing module: importorskip, or a find_spec guard (tests/gym).
_SKIP_ON = re.compile(r"""(?:importorskip|find_spec)\(\s*["']([\w.]+)["']""")


def _dev_requirements() -> list[Requirement]:
    data = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))
    requirements = [Requirement(r) for r in data["project"]["optional-dependencies"]["dev"]]
    return [r for r in requirements if r.name not in TOOLS]


def _module(requirement: Requirement) -> str:
    return MODULES.get(requirement.name, requirement.name.replace("-", "_"))


@pytest.mark.parametrize("requirement", _dev_requirements(), ids=str)
def test_declared_dev_dependency_imports(requirement: Requirement) -> None:
    importlib.import_module(_module(requirement))  # ImportError fails the run: no silent skip
    version = importlib.metadata.version(requirement.name)
    # An old version that imports may still lack what a test needs (and skip on it).
    assert requirement.specifier.contains(version, prereleases=True), (
        f"{requirement.name} {version} installed; the dev extra asks for {requirement}"
    )


def _skipped_on() -> dict[str, list[str]]:
    """Top-level module -> test files that skip when it is missing."""
    found: dict[str, list[str]] = {}
    for path in sorted((ROOT / "tests").rglob("*.py")):
        if path.resolve() == Path(__file__).resolve():
            continue
        for name in _SKIP_ON.findall(path.read_text(encoding="utf-8")):
            found.setdefault(name.split(".")[0], []).append(str(path.relative_to(ROOT)))
    return found


def test_the_scan_finds_the_known_skips() -> None:
    # Pins of today's guards (tests/experiments/sweep/test_cluster.py, tests/gym/conftest.py,
    # tests/gym/test_example.py): a scan that finds nothing would make the next test vacuous.
    assert {"ray", "gymnasium", "sklearn"} <= set(_skipped_on())


def test_every_module_a_test_skips_on_is_declared_in_dev() -> None:
    declared = {_module(r) for r in _dev_requirements()}
    undeclared = {
        name: files
        for name, files in _skipped_on().items()
        if name not in declared and name not in ROS_MODULES
    }
    # Declare it in pyproject's dev extra (so test_declared_dev_dependency_imports imports
    # it) or the tests that need it pass as skips wherever it is broken.
    assert not undeclared, f"skipped on, not in the dev extra: {undeclared}"
