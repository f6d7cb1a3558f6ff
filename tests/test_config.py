"""Tests of the generic configuration layer on a small dataclass tree."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import pytest

from taunav.config import (
    apply_overrides,
    config_keys,
    config_to_dict,
    load_overrides_file,
    parse_set_options,
)
from taunav.errors import ConfigError


class Model(enum.Enum):
    UNICYCLE = "unicycle"
    SKID_STEER = "skid-steer"


@dataclass(frozen=True)
class Spa:
    alpha_s: float = 0.4
    beta_s: float = 0.25
    enabled: bool = True

    def __post_init__(self) -> None:
        if self.alpha_s <= 0:
            raise ConfigError(f"alpha_s: expected > 0, got {self.alpha_s}")


@dataclass(frozen=True)
class Robot:
    model: Model = Model.UNICYCLE
    speed_mps: float = 0.5
    size_m: tuple[float, float] = (0.51, 0.43)
    name: str | None = None


@dataclass(frozen=True)
class Root:
    spa: Spa = field(default_factory=Spa)
    robot: Robot = field(default_factory=Robot)
    frames: int = 10


def test_dotted_overrides_coerce_strings_to_field_types() -> None:
    got = apply_overrides(
        Root(),
        parse_set_options(
            ["spa.alpha_s=0.3", "spa.enabled=false", "robot.model=skid-steer", "frames=4"]
        ),
    )
    assert got.spa.alpha_s == 0.3
    assert got.spa.enabled is False
    assert got.robot.model is Model.SKID_STEER
    assert got.frames == 4
    assert Root().spa.alpha_s == 0.4  # the original is a value, untouched


def test_nested_mapping_and_tuple() -> None:
    got = apply_overrides(Root(), {"robot": {"size_m": [0.6, 0.5], "name": "jackal"}})
    assert got.robot.size_m == (0.6, 0.5)
    assert got.robot.name == "jackal"


def test_unknown_key_suggests() -> None:
    with pytest.raises(ConfigError, match=r"spa\.alpha_sec.*did you mean 'spa\.alpha_s'"):
        apply_overrides(Root(), {"spa.alpha_sec": 1})


@pytest.mark.parametrize(
    ("key", "value", "expected"),
    [
        ("spa.alpha_s", "fast", "expected a finite number"),
        ("spa.alpha_s", "nan", "expected a finite number"),
        ("spa.enabled", "maybe", "expected true or false"),
        ("frames", 2.5, "expected an integer"),
        ("robot.model", "tank", "expected one of unicycle, skid-steer"),
        ("spa", 3, "is a section"),
        ("spa.alpha_s", -1, "alpha_s: expected > 0"),
    ],
)
def test_bad_values_are_typed_errors(key: str, value: object, expected: str) -> None:
    with pytest.raises(ConfigError, match=expected):
        apply_overrides(Root(), {key: value})


def test_keys_and_dict_round_trip() -> None:
    keys = config_keys(Root())
    assert "spa.alpha_s" in keys
    assert "robot.model" in keys
    data = config_to_dict(Root())
    assert data["robot"]["model"] == "unicycle"
    assert apply_overrides(Root(), data) == Root()


def test_set_option_without_equals() -> None:
    with pytest.raises(ConfigError, match="expected KEY=VALUE"):
        parse_set_options(["spa.alpha_s"])


def test_load_overrides_file(tmp_path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text("spa:\n  alpha_s: 0.5\n")
    assert apply_overrides(Root(), load_overrides_file(path)).spa.alpha_s == 0.5
    path.write_text("- 1\n")
    with pytest.raises(ConfigError, match="expected a mapping"):
        load_overrides_file(path)
    with pytest.raises(ConfigError, match="cannot read"):
        load_overrides_file(tmp_path / "missing.yaml")


def test_config_file_refuses_a_duplicate_key(tmp_path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text("spa:\n  alpha_s: 0.3\n  beta: 1\n  alpha_s: 0.5\n")
    with pytest.raises(
        ConfigError, match=r"c\.yaml:4:3: key 'alpha_s' appears twice \(lines 2 and 4\)"
    ):
        load_overrides_file(path)


def test_set_values_are_yaml_scalars_or_text() -> None:
    parsed = parse_set_options(["a=0.5", "b=[1, 2]", "c=corridor", "d=[1, 2", "e="])
    assert parsed == {"a": 0.5, "b": [1, 2], "c": "corridor", "d": "[1, 2", "e": ""}
    with pytest.raises(ConfigError, match=r"--set f:1:8: key 'x' appears twice"):
        parse_set_options(["f={x: 1, x: 2}"])
