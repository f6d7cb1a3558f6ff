"""Fuzzing sweep specs: the bundled example specs, mutated, as mappings and as YAML files.

A spec either validates (with every task's configuration built, :meth:`SweepSpec.tasks`) or
raises a ConfigError / WorldError naming the spec; never a bare error and never a hang on a
spec that asks for an absurd number of runs.
"""

from __future__ import annotations

import copy
import tempfile
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import strategies as st

from taunav.errors import ConfigError, TaunavError, WorldError
from taunav.experiments.sweep.parse import load_sweep_spec, sweep_spec_from_dict
from tests.fuzz.support import fuzz, yaml_values

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "sweeps"
SPECS = {path.stem: yaml.safe_load(path.read_text(encoding="utf-8"))
         for path in sorted(EXAMPLES.glob("*.yaml"))}  # fmt: skip
#: Values that stress the sweep's own checks: counts, families, distributions.
_SPECIAL: st.SearchStrategy[Any] = st.sampled_from([
    0, -1, 1, 2, 10**9, 2**70, 1.5, [], {}, "corridor", "corridr", None, True,
    {"family": "corridor"}, {"family": "bend", "width_m": [1, 2]}, {"uniform": [0, 1]},
    {"log_uniform": [0, 1]}, {"choice": []}, [0.1, 0.1], [1, "x"],
])  # fmt: skip


def _paths(data: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    found = []
    items = (data.items() if isinstance(data, dict)
             else enumerate(data) if isinstance(data, list) else ())  # fmt: skip
    for key, value in items:
        found.append((*prefix, key))
        found += _paths(value, (*prefix, key))
    return found


@st.composite
def specs(draw: st.DrawFn) -> dict[str, Any]:
    """An example spec (kept small: few seeds) with up to three mutations."""
    data: dict[str, Any] = copy.deepcopy(SPECS[draw(st.sampled_from(sorted(SPECS)))])
    data["seeds"] = draw(st.sampled_from([1, 2, [0, 3]]))
    for _ in range(draw(st.integers(0, 3))):
        path = draw(st.sampled_from(_paths(data)))
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        action = draw(st.sampled_from(["value", "special", "drop", "typo"]))
        if action == "value":
            parent[path[-1]] = draw(yaml_values)
        elif action == "special":
            parent[path[-1]] = copy.deepcopy(draw(_SPECIAL))  # shared objects: copy
        elif action == "drop":
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent[f"{path[-1]}x"] = parent.pop(path[-1])
    return data


def _check_error(error: TaunavError, source: str) -> None:
    assert isinstance(error, ConfigError | WorldError), repr(error)
    assert source in str(error), error


def _from_dict(data: dict[str, Any]) -> None:
    try:
        spec = sweep_spec_from_dict(data, source="fuzz.yaml")
    except TaunavError as exc:
        _check_error(exc, "fuzz.yaml")
        return
    assert spec.tasks()


test_spec, test_spec_deep = fuzz(specs(), examples=40)(_from_dict)


def _from_text(data: dict[str, Any], cut: float) -> None:
    text = yaml.safe_dump(data)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "spec.yaml"
        path.write_text(text[: int(len(text) * cut)], encoding="utf-8")
        try:
            spec = load_sweep_spec(path)
        except TaunavError as exc:
            _check_error(exc, str(path))
            return
        assert spec.tasks()


test_spec_file, test_spec_file_deep = fuzz(specs(), st.floats(0.0, 1.0), examples=20)(_from_text)


def test_a_billion_seeds_is_refused_before_any_task_is_built() -> None:
    # seeds: 10**9 built a tuple of a billion seeds and then a billion tasks: a hang.
    data = {**copy.deepcopy(SPECS["gains"]), "seeds": 10**9}
    with pytest.raises(ConfigError, match=r"fuzz.yaml: seeds: expected"):
        sweep_spec_from_dict(data, source="fuzz.yaml")


def test_a_product_beyond_the_run_limit_names_its_factors() -> None:
    # gains: 1 world x 6 kf x 6 km x 5000 seeds = 180000 runs > 100000.
    data = {**copy.deepcopy(SPECS["gains"]), "seeds": 5000}
    with pytest.raises(ConfigError, match=r"seeds: 1 x 6 x 6 x 1 x 5000 .* = 180000 runs; "
                                          r"expected at most 100000"):  # fmt: skip
        sweep_spec_from_dict(data, source="fuzz.yaml")


def test_a_billion_random_samples_is_refused() -> None:
    data = {
        "worlds": ["corridor"],
        "seeds": 1,
        "random": {"samples": 10**9, "params": {"robot.speed_mps": {"uniform": [0.3, 1]}}},
    }
    with pytest.raises(ConfigError, match=r"random.samples: expected an integer in \[1, 100000\]"):
        sweep_spec_from_dict(data, source="fuzz.yaml")
