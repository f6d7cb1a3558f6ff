"""Sweep specs: parsing, validation of every key and value, expansion into tasks, hashes."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.errors import ConfigError, WorldError
from taunav.experiments.sweep_spec import (
    SAMPLE_COLUMN,
    Distribution,
    load_sweep_spec,
    sweep_spec_from_dict,
    with_bernoulli_p,
)
from taunav.sim.world import load_world

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "sweeps"

#: The form of the issue that evaluation uses.
ISSUE_SPEC = {
    "worlds": ["corridor", "l-turn"],
    "seeds": 3,
    "grid": {"spa.alpha_s": [0.3, 0.4], "robot.speed_mps": [0.4, 0.6]},
}


def test_issue_form_expands_to_the_full_product() -> None:
    spec = sweep_spec_from_dict(ISSUE_SPEC)
    tasks = spec.tasks()
    # 2 worlds x (2 x 2 grid points) x 3 seeds
    assert len(tasks) == 24
    assert spec.swept_keys() == ("spa.alpha_s", "robot.speed_mps")
    assert spec.seeds == (0, 1, 2)
    first = dict(tasks[0].columns)
    assert first == {"world": "corridor", "seed": 0, "spa.alpha_s": 0.3, "robot.speed_mps": 0.4}
    # world-major, then grid point (product in key order), then seed
    assert [dict(t.columns)["world"] for t in tasks[:12]] == ["corridor"] * 12
    assert [dict(t.columns)["seed"] for t in tasks[:3]] == [0, 1, 2]
    assert dict(tasks[3].columns)["robot.speed_mps"] == 0.6
    assert len({t.key for t in tasks}) == 24
    assert dict(tasks[0].overrides) == {"spa.alpha_s": 0.3, "robot.speed_mps": 0.4}


def test_task_keys_depend_on_world_seed_and_values_only() -> None:
    a = sweep_spec_from_dict(ISSUE_SPEC).tasks()
    b = sweep_spec_from_dict({**ISSUE_SPEC, "config": {"camera.width_px": 188}}).tasks()
    assert [t.key for t in a] == [t.key for t in b]  # fixed config is the spec hash's business
    reordered = {**ISSUE_SPEC, "grid": {"robot.speed_mps": [0.4, 0.6], "spa.alpha_s": [0.3, 0.4]}}
    assert {t.key for t in sweep_spec_from_dict(reordered).tasks()} == {t.key for t in a}


def test_spec_hash_covers_spec_and_world_content(tmp_path: Path) -> None:
    base = sweep_spec_from_dict(ISSUE_SPEC)
    assert base.spec_hash() == sweep_spec_from_dict(dict(ISSUE_SPEC)).spec_hash()
    assert base.spec_hash() != sweep_spec_from_dict({**ISSUE_SPEC, "seeds": 4}).spec_hash()
    world_file = tmp_path / "w.yaml"
    data = yaml.safe_load(Path("src/taunav/sim/worlds/corridor.yaml").read_text())
    world_file.write_text(yaml.safe_dump(data))
    spec = {"worlds": ["w.yaml"], "seeds": 1}
    before = sweep_spec_from_dict(spec, base_dir=tmp_path).spec_hash()
    data["time_limit_s"] = 99
    world_file.write_text(yaml.safe_dump(data))
    assert sweep_spec_from_dict(spec, base_dir=tmp_path).spec_hash() != before


def test_values_are_coerced_to_their_field_type() -> None:
    spec = sweep_spec_from_dict(
        {"worlds": ["corridor"], "seeds": [0, 4], "grid": {"robot.speed_mps": [1, "0.5"],
                                                             "robot.model": ["unicycle"]}}
    )  # fmt: skip
    assert dict(spec.grid)["robot.speed_mps"] == (1.0, 0.5)
    assert all(isinstance(v, float) for v in dict(spec.grid)["robot.speed_mps"])
    assert dict(spec.grid)["robot.model"] == ("unicycle",)
    assert spec.seeds == (0, 4)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"grid": {"spa.alpah_s": [0.3]}}, r"grid\.spa\.alpah_s.*did you mean 'spa\.alpha_s'"),
        ({"grid": {"world.q": [0.1]}}, r"unknown world key 'world\.q'.*world\.p"),
        ({"grid": {}}, r"grid: expected a non-empty mapping"),
        ({"grid": {"spa.alpha_s": []}}, r"grid\.spa\.alpha_s: expected a non-empty list"),
        ({"grid": {"spa.alpha_s": 0.3}}, r"grid\.spa\.alpha_s: expected a non-empty list.*config"),
        ({"grid": {"spa.alpha_s": ["fast"]}}, r"grid\.spa\.alpha_s\[0\].*expected a finite number"),
        ({"grid": {"spa.enabled": ["maybe"]}}, r"spa\.enabled.*expected true or false"),
        ({"grid": {"robot.model": ["hovercraft"]}}, r"robot\.model.*expected one of"),
        ({"grid": {"spa.alpha_s": [0.3, 0.3]}}, r"listed twice"),
        ({"grid": {"spa": [1]}}, r"grid\.spa:.*section"),
        ({"grid": {"world.p": [1.5]}}, r"world\.p: expected a number in \[0, 1\]"),
        ({"seeds": 0}, r"seeds: expected a count >= 1"),
        ({"seeds": [1, 1]}, r"seeds: a seed is listed twice"),
        ({"seeds": True}, r"seeds"),
        ({"worlds": []}, r"worlds: expected a non-empty list"),
        ({"worlds": ["coridor"]}, r"worlds\[0\].*did you mean 'corridor'"),
        ({"worlds": ["corridor", "corridor"]}, r"worlds\[1\]: repeats world 'corridor'"),
        ({"wrlds": ["corridor"]}, r"wrlds: unknown key; did you mean 'worlds'"),
        (
            {"config": {"spa.alpha_s": 0.3}},
            r"grid\.spa\.alpha_s: spa\.alpha_s is also set in config",
        ),
        ({"config": {"camera.hfov": 90}}, r"config\.camera\.hfov.*did you mean 'camera\.hfov_deg'"),
    ],
)
def test_bad_specs_name_the_field(change: dict, match: str) -> None:
    data = {"worlds": ["corridor"], "seeds": 2, "grid": {"spa.alpha_s": [0.3, 0.4]}, **change}
    with pytest.raises((ConfigError, WorldError), match=match):
        sweep_spec_from_dict(data, source="s.yaml")


def test_an_invalid_combination_is_named() -> None:
    # settle_s must stay below alpha_s: 0.35 is fine with alpha 0.4, not with 0.3.
    data = {"worlds": ["corridor"], "seeds": 1,
            "grid": {"spa.alpha_s": [0.4, 0.3], "spa.settle_s": [0.35]}}  # fmt: skip
    with pytest.raises(ConfigError, match=r"combination spa\.alpha_s=0\.3, spa\.settle_s=0\.35"):
        sweep_spec_from_dict(data)


def test_spec_files_report_missing_and_broken_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"nope\.yaml: cannot read"):
        load_sweep_spec(tmp_path / "nope.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("worlds: [corridor\n")
    with pytest.raises(ConfigError, match=r"broken\.yaml:\d+:\d+: not valid YAML"):
        load_sweep_spec(broken)
    empty = tmp_path / "empty.yaml"
    empty.write_text("")
    with pytest.raises(ConfigError, match="empty"):
        load_sweep_spec(empty)


def test_set_overrides_join_the_fixed_config() -> None:
    spec = sweep_spec_from_dict(ISSUE_SPEC, overrides={"camera.width_px": "188"})
    assert dict(spec.config) == {"camera.width_px": 188}
    assert dict(spec.tasks()[0].overrides)["camera.width_px"] == 188
    with pytest.raises(ConfigError, match="also set in config"):
        sweep_spec_from_dict(ISSUE_SPEC, overrides={"spa.alpha_s": 0.5})


def test_world_p_rewrites_every_bernoulli_texture_and_keeps_seeds() -> None:
    world = load_world("l-turn")
    dense = with_bernoulli_p(world, 0.1)
    assert [w.texture.p for w in dense.walls] == [0.1] * len(world.walls)
    assert [w.texture.seed for w in dense.walls] == [w.texture.seed for w in world.walls]
    assert dense.walls[0].points == world.walls[0].points
    assert dense.name == world.name
    spec = sweep_spec_from_dict({"worlds": ["corridor"], "seeds": 1, "grid": {"world.p": [0.02]}})
    task = spec.tasks()[0]
    assert task.world_p == 0.02
    assert "world.p" not in dict(task.overrides)
    assert task.world.build(p=task.world_p).walls[0].texture.p == 0.02


def test_world_p_needs_a_bernoulli_texture(tmp_path: Path) -> None:
    data = yaml.safe_load(Path("src/taunav/sim/worlds/corridor.yaml").read_text())
    for wall in data["walls"]:
        wall["texture"] = {"kind": "noise", "seed": 1}
    (tmp_path / "plain.yaml").write_text(yaml.safe_dump(data))
    spec = {"worlds": ["plain.yaml"], "seeds": 1, "grid": {"world.p": [0.1]}}
    with pytest.raises(ConfigError, match=r"worlds \(plain\.yaml\).*no bernoulli texture"):
        sweep_spec_from_dict(spec, base_dir=tmp_path)


def test_family_entries_expand_their_lists() -> None:
    spec = sweep_spec_from_dict(
        {"worlds": [{"family": "bend", "width_m": [2.0, 3.0], "bend_deg": [45, 90]}],
         "seeds": 1, "grid": {"world.p": [0.02, 0.08]}}
    )  # fmt: skip
    assert len(spec.worlds) == 4
    assert spec.swept_keys() == ("world.width_m", "world.bend_deg", "world.p")
    tasks = spec.tasks()
    assert len(tasks) == 8
    last = dict(tasks[-1].columns)
    assert last == {"world": "family:bend", "seed": 0, "world.width_m": 3.0,
                    "world.bend_deg": 90.0, "world.p": 0.08}  # fmt: skip
    built = tasks[-1].world.build(p=tasks[-1].world_p)
    assert built.walls[0].texture.p == 0.08


@pytest.mark.parametrize(
    ("entry", "match"),
    [
        ({"family": "corridr"}, r"unknown family 'corridr'; did you mean 'corridor'"),
        ({"family": "bend", "widht_m": 2.0}, r"widht_m: unknown parameter.*did you mean 'width_m'"),
        ({"family": "bend", "width_m": []}, r"width_m: expected a value or a non-empty list"),
        ({"family": "bend", "width_m": ["wide"]}, r"width_m: expected numbers"),
        ({"family": "bend", "bend_deg": 170}, r"bend_deg: expected a number in \[0, 150\]"),
        ({"family": "corridor", "width_m": 0.5}, r"width_m: expected a number > 0\.6"),
        ({"width_m": 2.0}, r"needs 'family'"),
    ],
)
def test_bad_family_entries(entry: dict, match: str) -> None:
    with pytest.raises((ConfigError, WorldError), match=match):
        sweep_spec_from_dict({"worlds": [entry], "seeds": 1})


def test_family_p_and_world_p_together_are_refused() -> None:
    with pytest.raises(ConfigError, match="set it in one place"):
        sweep_spec_from_dict(
            {"worlds": [{"family": "corridor", "p": 0.05}], "seeds": 1,
             "grid": {"world.p": [0.01]}}
        )  # fmt: skip


def test_random_sampling_is_seeded_and_crossed_with_the_grid() -> None:
    data = {
        "worlds": ["corridor"],
        "seeds": 2,
        "grid": {"spa.alpha_s": [0.3, 0.4]},
        "random": {
            "samples": 5,
            "seed": 7,
            "params": {
                "laws.kf": {"uniform": [0.05, 0.5]},
                "laws.km": {"log_uniform": [0.001, 0.1]},
                "scene.confirm_count": {"int_uniform": [1, 3]},
                "robot.model": {"choice": ["unicycle", "skid-steer"]},
            },
        },
    }
    spec = sweep_spec_from_dict(data)
    tasks = spec.tasks()
    assert len(tasks) == 2 * 5 * 2
    assert spec.swept_keys()[-1] == SAMPLE_COLUMN
    values = [dict(t.columns) for t in tasks]
    assert all(0.05 <= v["laws.kf"] < 0.5 for v in values)
    assert all(0.001 <= v["laws.km"] < 0.1 for v in values)
    assert {v["scene.confirm_count"] for v in values} <= {1, 2, 3}
    assert {v["robot.model"] for v in values} <= {"unicycle", "skid-steer"}
    again = sweep_spec_from_dict(data).tasks()
    assert [t.columns for t in again] == [t.columns for t in tasks]
    other = sweep_spec_from_dict({**data, "random": {**data["random"], "seed": 8}}).tasks()
    assert [t.columns for t in other] != [t.columns for t in tasks]
    assert spec.random is not None
    assert [s.distribution for s in spec.random.params][:2] == [
        Distribution.UNIFORM, Distribution.LOG_UNIFORM,
    ]  # fmt: skip


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"laws.kf": {"gaussian": [0, 1]}}, r"unknown distribution 'gaussian'"),
        ({"laws.kf": {"uniform": [0.5, 0.1]}}, r"expected low < high"),
        ({"laws.kf": {"log_uniform": [0.0, 0.1]}}, r"expected 0 < low < high"),
        ({"laws.kf": {"uniform": [0.1]}}, r"expected \[low, high\]"),
        ({"scene.confirm_count": {"uniform": [1, 3]}}, r"confirm_count.*expected an integer"),
        ({"spa.alpha_s": {"uniform": [0.1, 0.2]}}, r"also in grid"),
    ],
)
def test_bad_random_params(params: dict, match: str) -> None:
    data = {"worlds": ["corridor"], "seeds": 1, "grid": {"spa.alpha_s": [0.4]},
            "random": {"samples": 3, "params": params}}  # fmt: skip
    with pytest.raises(ConfigError, match=match):
        sweep_spec_from_dict(data)


@settings(max_examples=25, deadline=None)
@given(
    alphas=st.lists(st.floats(0.05, 2.0), min_size=1, max_size=4, unique=True),
    speeds=st.lists(st.floats(0.1, 1.5), min_size=1, max_size=3, unique=True),
    seeds=st.integers(1, 4),
)
def test_task_count_is_the_product_and_keys_are_unique(alphas, speeds, seeds) -> None:
    spec = sweep_spec_from_dict(
        {"worlds": ["corridor"], "seeds": seeds,
         "grid": {"spa.alpha_s": alphas, "robot.speed_mps": speeds}}
    )  # fmt: skip
    tasks = spec.tasks()
    assert len(tasks) == len(alphas) * len(speeds) * seeds
    assert len({t.key for t in tasks}) == len(tasks)
    assert all(math.isfinite(dict(t.columns)["spa.alpha_s"]) for t in tasks)


def test_the_example_specs_are_valid() -> None:
    density = load_sweep_spec(EXAMPLES / "density.yaml")
    assert len(density.tasks()) == 10 * 2 * 5
    assert dict(density.grid)["world.p"][0] == 0.01
    gains = load_sweep_spec(EXAMPLES / "gains.yaml")
    assert gains.swept_keys() == ("laws.kf", "laws.km")


def test_spec_file_refuses_a_duplicate_key(tmp_path: Path) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text("worlds: [corridor]\nseeds: [1]\ngrid:\n  spa.alpha_s: [0.3]\nseeds: [2]\n")
    with pytest.raises(
        ConfigError, match=r"spec\.yaml:5:1: key 'seeds' appears twice \(lines 2 and 5\)"
    ):
        load_sweep_spec(spec)
