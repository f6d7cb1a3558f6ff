"""Reading sweep specs (taunav.experiments.sweep.parse): validation of every key and value."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from taunav.errors import ConfigError, WorldError
from taunav.experiments.sweep.parse import load_sweep_spec, sweep_spec_from_dict

from .support import ISSUE_SPEC

EXAMPLES = Path(__file__).resolve().parents[3] / "examples" / "sweeps"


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


def test_world_p_needs_a_bernoulli_texture(tmp_path: Path) -> None:
    data = yaml.safe_load(Path("src/taunav/sim/worlds/corridor.yaml").read_text())
    for wall in data["walls"]:
        wall["texture"] = {"kind": "noise", "seed": 1}
    (tmp_path / "plain.yaml").write_text(yaml.safe_dump(data))
    spec = {"worlds": ["plain.yaml"], "seeds": 1, "grid": {"world.p": [0.1]}}
    with pytest.raises(ConfigError, match=r"worlds \(plain\.yaml\).*no bernoulli texture"):
        sweep_spec_from_dict(spec, base_dir=tmp_path)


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
