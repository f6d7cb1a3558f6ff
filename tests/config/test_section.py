"""The mechanism of every configuration section (taunav.config.section): pydantic v2, one error.

Pins one case of each kind of refusal with its exact message: a number out of its range names
the key and the range, a bool is no integer or number, a string no number, NaN no number, an
unknown key gets a "did you mean"; and every field of the configuration has a description,
which is what keeps docs/config.md and the ROS parameter descriptions complete.
"""

from __future__ import annotations

import dataclasses
import math
import re
from typing import Annotated, Any

import pytest
from pydantic import Field

from taunav.config import (
    CameraConfig,
    LawsConfig,
    RobotConfig,
    RunConfig,
    SensorEffects,
    SpaConfig,
    TrackerConfig,
    apply_overrides,
)
from taunav.config.section import (
    FINITE_NUMBER,
    config_section,
    field_description,
    field_range,
    is_section,
    section_fields,
)
from taunav.config.sensor import SensorFault
from taunav.errors import ConfigError
from taunav.ros.params import NodeOptions


@config_section(prefix="demo")
class _Demo:
    """A section made for these tests."""

    rate_hz: Annotated[float, Field(gt=0.0, le=60.0)] = 10.0
    """A rate."""
    count: Annotated[int, Field(ge=1)] = 2
    """A count."""
    sizes: Annotated[tuple[Annotated[int, Field(ge=1)], ...], Field(strict=False)] = (1, 2)
    """Sizes."""
    gain: Annotated[float, Field(gt=0.0)] | None = None
    """An optional gain."""
    on: bool = True
    """A switch."""


def _message(make: Any) -> str:
    with pytest.raises(ConfigError) as info:
        make()
    return str(info.value)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        # Out of range: the key, the range from the Field (gt=0 -> "(", le=60 -> "]"), the value.
        (
            lambda: _Demo(rate_hz=61.0),
            "demo.rate_hz: expected a finite number in (0, 60], got 61.0",
        ),
        (lambda: _Demo(rate_hz=0), "demo.rate_hz: expected a finite number in (0, 60], got 0.0"),
        (lambda: _Demo(count=0), "demo.count: expected an integer >= 1, got 0"),
        # Bools are ints in Python; strict mode refuses them for numbers, and 2.0 for an int.
        (lambda: _Demo(count=True), "demo.count: expected an integer >= 1, got True"),
        (lambda: _Demo(count=2.0), "demo.count: expected an integer >= 1, got 2.0"),  # type: ignore[arg-type]
        (
            lambda: _Demo(rate_hz=True),
            "demo.rate_hz: expected a finite number in (0, 60], got True",
        ),
        (lambda: _Demo(rate_hz="5"), "demo.rate_hz: expected a finite number in (0, 60], got '5'"),  # type: ignore[arg-type]
        (lambda: _Demo(on=1), "demo.on: expected true or false, got 1"),  # type: ignore[arg-type]
        (
            lambda: _Demo(rate_hz=math.nan),
            "demo.rate_hz: expected a finite number in (0, 60], got nan",
        ),
        (lambda: _Demo(gain=math.inf), "demo.gain: expected a finite number > 0, got inf"),
        # An element of a tuple: its index, and the element's own range.
        (lambda: _Demo(sizes=[3, 0]), "demo.sizes[1]: expected an integer >= 1, got 0"),  # type: ignore[arg-type]
        (lambda: _Demo(rate_hzz=1.0), "demo.rate_hzz: unknown key; did you mean 'rate_hz'?"),  # type: ignore[call-arg]
        (
            lambda: _Demo(xyz=1.0),  # type: ignore[call-arg]
            "demo.xyz: unknown key; expected one of rate_hz, count, sizes, gain, on",
        ),
    ],
)
def test_refusals_name_the_key_the_range_and_the_value(make: Any, message: str) -> None:
    assert _message(make) == message


def test_accepted_values_are_converted_and_typed() -> None:
    demo = _Demo(rate_hz=5, sizes=[4, 5], gain=None)  # type: ignore[arg-type]
    assert (demo.rate_hz, type(demo.rate_hz)) == (5.0, float)  # an int is a number
    assert demo.sizes == (4, 5)  # a list is a tuple
    with pytest.raises(dataclasses.FrozenInstanceError):
        demo.rate_hz = 6.0  # type: ignore[misc]
    # dataclasses.replace validates again.
    with pytest.raises(ConfigError, match=r"^demo\.count: expected an integer >= 1, got 0$"):
        dataclasses.replace(demo, count=0)
    with pytest.raises(
        TypeError, match=r"^SensorFault\(\): missing required argument 'duration_s'$"
    ):
        SensorFault(kind="freeze", at_s=1.0)  # type: ignore[call-arg, arg-type]


@pytest.mark.parametrize(
    ("make", "message"),
    [
        # The controller's sections say "a value in" (their messages before pydantic).
        (
            lambda: SpaConfig(alpha_s=61.0),
            "SpaConfig.alpha_s: expected a value in (0, 60], got 61.0",
        ),
        (
            lambda: SpaConfig(min_frames=True),
            "SpaConfig.min_frames: expected an integer in [1, 100000], got True",
        ),
        (lambda: LawsConfig(kf=True), "LawsConfig.kf: expected a number in [0, 100], got True"),
        (lambda: LawsConfig(km="0.1"), "LawsConfig.km: expected a number in [0, 100], got '0.1'"),  # type: ignore[arg-type]
        (
            lambda: SpaConfig(alpah_s=0.3),  # type: ignore[call-arg]
            "SpaConfig.alpah_s: unknown key; did you mean 'alpha_s'?",
        ),
        (
            lambda: SensorEffects(noise_std_gray=math.nan),
            "sensor.noise_std_gray: expected a finite number >= 0, got nan",
        ),
        (
            lambda: SensorEffects(vignetting=1.0),
            "sensor.vignetting: expected a finite number in [0, 1), got 1.0",
        ),
        (
            lambda: TrackerConfig(max_features=(250, 0, 250)),
            "TrackerConfig.max_features[1]: expected an integer >= 1, got 0",
        ),
        (
            lambda: CameraConfig(hfov_deg=math.nan),
            "camera.hfov_deg: expected a number in (0, 180), got nan",
        ),
        (lambda: RobotConfig(max_accel_mps2=math.nan), "RobotConfig.max_accel_mps2"),
        # A check across fields (__post_init__) comes out as it was raised.
        (lambda: SpaConfig(settle_s=0.5), "SpaConfig.settle_s: expected < alpha_s (0.4), got 0.5"),
    ],
)
def test_sections_messages(make: Any, message: str) -> None:
    assert _message(make).startswith(message)


def test_strings_reach_a_section_only_through_the_override_layer() -> None:
    # "--set laws.km=0.3" arrives as text; the override layer converts it to the field's type.
    assert apply_overrides(RunConfig(), {"laws.km": "0.3", "spa.enabled": "off"}).laws.km == 0.3
    with pytest.raises(ConfigError, match=re.escape("laws: LawsConfig.km: expected a value in")):
        apply_overrides(RunConfig(), {"laws.km": "300"})
    # inf is a number only where a field says so: "no limit" for an acceleration.
    assert RobotConfig(max_accel_mps2=math.inf).max_accel_mps2 == math.inf
    with pytest.raises(ConfigError, match=r"SpaConfig\.alpha_s"):
        SpaConfig(alpha_s=math.inf)


def _sections(root: object) -> list[type]:
    """Every section class of a configuration tree, root first."""
    found = [type(root)]
    for field in dataclasses.fields(root):  # type: ignore[arg-type]
        value = getattr(root, field.name)
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            found += _sections(value)
    return found


ALL_SECTIONS = [*_sections(RunConfig()), SensorFault, NodeOptions, type(RunConfig().pipeline())]


@pytest.mark.parametrize("cls", ALL_SECTIONS, ids=lambda cls: cls.__name__)
def test_every_field_has_a_description(cls: type) -> None:
    assert is_section(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    assert names == list(section_fields(cls))
    missing = [name for name in names if not field_description(cls, name).strip()]
    assert not missing, (
        f"{cls.__name__}: no description (a docstring under the field) for {missing}"
    )


def test_field_range_reads_the_schema() -> None:
    assert FINITE_NUMBER.range == "a finite number"
    assert field_range(_Demo, "rate_hz") == "(0, 60]"
    assert field_range(_Demo, "count") == ">= 1"
    assert field_range(_Demo, "sizes") == ">= 1 each"
    assert field_range(_Demo, "gain") == "> 0"  # inside "| None"
    assert field_range(_Demo, "on") == ""
    assert field_range(SpaConfig, "min_frames") == "[1, 100000]"
    assert field_range(CameraConfig, "width_px") == "(1, 16385)"
