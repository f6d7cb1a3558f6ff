"""Sweep specs (taunav.experiments.sweep.spec): expansion into tasks, keys, hashes, world.p."""

from __future__ import annotations

import math
from pathlib import Path

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.experiments.sweep.parse import sweep_spec_from_dict
from taunav.experiments.sweep.spec import SAMPLE_COLUMN, Distribution, with_bernoulli_p
from taunav.sim.world import load_world

from .support import ISSUE_SPEC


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


@settings(max_examples=25, deadline=None)
@given(
    # alpha_s must exceed spa.settle_s (default 0.05 s).
    alphas=st.lists(st.floats(0.06, 2.0), min_size=1, max_size=4, unique=True),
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
