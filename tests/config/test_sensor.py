"""The ``sensor`` section (taunav.config.sensor) and the camera's lens keys (camera.k1, k2)."""

from __future__ import annotations

import dataclasses
import math
import re
from typing import TYPE_CHECKING, Any

import pytest

from taunav.config import (
    CameraConfig,
    RunConfig,
    SensorConfig,
    SensorEffects,
    SensorProfile,
    apply_overrides,
    config_keys,
    config_to_dict,
    load_overrides_file,
    parse_set_options,
    run_config,
)
from taunav.config.camera import radial_fold_radius
from taunav.errors import ConfigError

if TYPE_CHECKING:
    from pathlib import Path

SENSOR_KEYS = (
    "noise_std_gray",
    "gain_jitter",
    "exposure_s",
    "blur_samples",
    "drop_probability",
    "shading",
    "shading_falloff_m",
    "vignetting",
    "gamma",
)

# -- profiles ------------------------------------------------------------------------------------


def test_ideal_is_the_default_and_switches_everything_off() -> None:
    effects = SensorConfig().resolve()
    assert SensorConfig().profile is SensorProfile.IDEAL
    assert effects == SensorEffects()
    assert effects.ideal
    assert not effects.enabled
    assert (effects.noise_std_gray, effects.gain_jitter, effects.exposure_s) == (0.0, 0.0, 0.0)
    assert (effects.drop_probability, effects.shading, effects.vignetting) == (0.0, 0.0, 0.0)
    assert effects.gamma == 1.0
    assert RunConfig().sensor == SensorConfig()


def test_indoor_meets_the_contract() -> None:
    # DESIGN section 9: indoor is at least noise 4, jitter 0.06, exposure 1/120 s, drops 2 %.
    indoor = SensorConfig(profile=SensorProfile.INDOOR).resolve()
    assert indoor.noise_std_gray >= 4.0
    assert indoor.gain_jitter >= 0.06
    assert indoor.exposure_s >= 1.0 / 120.0
    assert indoor.drop_probability >= 0.02
    # The documented numbers (docs/sensor.md).
    assert dataclasses.asdict(indoor) == {
        "noise_std_gray": 5.0,
        "gain_jitter": 0.08,
        "exposure_s": 1.0 / 120.0,
        "blur_samples": 3,
        "drop_probability": 0.03,
        "shading": 0.5,
        "shading_falloff_m": 10.0,
        "vignetting": 0.25,
        "gamma": 1.0,
        "faults": (),
        "gyro_noise_radps": 0.005,
        "gyro_bias_radps": 0.003,
    }
    assert indoor.enabled
    assert indoor.blurs


def test_dim_meets_the_contract_and_is_worse_than_indoor() -> None:
    # DESIGN section 9: dim is at least noise 8, jitter 0.12, exposure 1/60 s, drops 5 %.
    dim = SensorConfig(profile=SensorProfile.DIM).resolve()
    indoor = SensorConfig(profile=SensorProfile.INDOOR).resolve()
    assert dim.noise_std_gray >= 8.0
    assert dim.gain_jitter >= 0.12
    assert dim.exposure_s >= 1.0 / 60.0
    assert dim.drop_probability >= 0.05
    assert dim.vignetting > indoor.vignetting
    assert dim.shading > indoor.shading
    assert dim.exposure_s <= 1.0 / 60.0  # at most a frame period of the default 60 Hz camera


# -- overrides ------------------------------------------------------------------------------------


def test_overrides_win_over_the_profile() -> None:
    config = SensorConfig(profile=SensorProfile.INDOOR, noise_std_gray=2.0, gamma=2.2)
    effects = config.resolve()
    indoor = SensorConfig(profile=SensorProfile.INDOOR).resolve()
    assert effects.noise_std_gray == 2.0
    assert effects.gamma == 2.2
    assert dataclasses.replace(effects, noise_std_gray=5.0, gamma=1.0) == indoor
    # On the ideal profile an override switches on that effect alone.
    assert SensorConfig(vignetting=0.3).resolve() == SensorEffects(vignetting=0.3)
    # An override of 0 switches a profile's effect off.
    assert (
        SensorConfig(profile=SensorProfile.DIM, drop_probability=0).resolve().drop_probability == 0
    )


def test_set_options_reach_the_section() -> None:
    config = run_config(parse_set_options(["sensor.profile=indoor", "sensor.noise_std_gray=2"]))
    assert config.sensor == SensorConfig(profile=SensorProfile.INDOOR, noise_std_gray=2.0)
    # null is "the profile's" again.
    again = apply_overrides(config, parse_set_options(["sensor.noise_std_gray=null"]))
    assert again.sensor.noise_std_gray is None
    assert again.sensor.resolve().noise_std_gray == 5.0
    assert run_config({"sensor.blur_samples": "4"}).sensor.resolve().blur_samples == 4
    assert run_config({"sensor.profile": "DIM"}).sensor.profile is SensorProfile.DIM


def test_config_file_with_a_sensor_section(tmp_path: Path) -> None:
    path = tmp_path / "run.yaml"
    path.write_text("sensor: {profile: indoor, noise_std_gray: 2}\n", encoding="utf-8")
    config = run_config(load_overrides_file(path))
    assert config.sensor.profile is SensorProfile.INDOOR
    assert config.sensor.resolve().noise_std_gray == 2.0
    assert config.sensor.resolve().vignetting == 0.25


def test_keys_and_round_trip() -> None:
    keys = config_keys(RunConfig())
    assert {f"sensor.{name}" for name in ("profile", *SENSOR_KEYS)} <= set(keys)
    assert {"camera.k1", "camera.k2"} <= set(keys)
    config = run_config({"sensor.profile": "dim", "sensor.shading": 0.2, "camera.k1": 0.05})
    data = config_to_dict(config)
    assert data["sensor"]["profile"] == "dim"
    assert data["sensor"]["noise_std_gray"] is None
    assert apply_overrides(RunConfig(), data) == config


# -- validation ------------------------------------------------------------------------------------

BAD_VALUES: list[tuple[str, Any]] = [
    ("noise_std_gray", -1.0),
    ("noise_std_gray", math.nan),
    ("gain_jitter", math.inf),
    ("exposure_s", -0.01),
    ("blur_samples", 1),
    ("blur_samples", 65),
    ("blur_samples", 2.5),
    ("drop_probability", 1.0),
    ("shading", 1.5),
    ("shading", -0.1),
    ("shading_falloff_m", -1.0),
    ("vignetting", 1.0),
    ("gamma", 0.5),
    ("gamma", 5.0),
    ("gamma", True),
]


@pytest.mark.parametrize(("key", "value"), BAD_VALUES)
def test_bad_values_are_config_errors_naming_the_key(key: str, value: Any) -> None:
    with pytest.raises(ConfigError, match=re.escape(f"sensor.{key}")):
        SensorConfig(**{key: value})
    with pytest.raises(ConfigError, match=re.escape(f"sensor.{key}")):
        SensorEffects(**{key: value})
    if not isinstance(value, bool) and not (isinstance(value, float) and not math.isfinite(value)):
        with pytest.raises(ConfigError, match=re.escape(f"sensor.{key}")):
            run_config({f"sensor.{key}": value})


def test_bad_profile_lists_the_profiles() -> None:
    with pytest.raises(
        ConfigError, match=re.escape("sensor.profile: expected one of ideal, indoor, dim")
    ):
        run_config({"sensor.profile": "bright"})
    with pytest.raises(ConfigError, match=re.escape("sensor.profile")):
        SensorConfig(profile="indoor")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=re.escape("unknown configuration key 'sensor.noise'")):
        run_config({"sensor.noise": 3})


# -- the camera's lens ---------------------------------------------------------------------------


def test_camera_distortion_keys() -> None:
    camera = CameraConfig()
    assert (camera.k1, camera.k2) == (0.0, 0.0)
    assert not camera.has_distortion
    lens = CameraConfig(focal_x_px=360.0, k1=-0.24, k2=0.05)
    assert lens.has_distortion
    assert lens.distortion == (-0.24, 0.05, 0.0, 0.0)
    assert run_config({"camera.k1": 0.05}).camera.k1 == 0.05
    # A barrel lens on the default 122 deg pinhole folds early: k1 = -0.1 already does.
    with pytest.raises(ConfigError, match="folds over"):
        run_config({"camera.k1": -0.1})
    with pytest.raises(ConfigError, match=re.escape("camera.k2")):
        CameraConfig(k2=math.nan)


def test_radial_fold_radius() -> None:
    assert radial_fold_radius(0.0, 0.0) == math.inf
    assert radial_fold_radius(0.1, 0.0) == math.inf
    # k2 = 0: 1 + 3 k1 r^2 = 0.
    assert radial_fold_radius(-0.24, 0.0) == pytest.approx(math.sqrt(1 / 0.72))
    # No real root of 1 + 3 k1 s + 5 k2 s^2: never folds.
    assert radial_fold_radius(-0.24, 0.05) == math.inf
    fold = radial_fold_radius(0.1, -0.02)
    assert 1.0 + 3 * 0.1 * fold**2 - 5 * 0.02 * fold**4 == pytest.approx(0.0, abs=1e-12)


def test_a_lens_that_folds_inside_the_image_is_a_config_error() -> None:
    # The default 122 deg pinhole has its corners at normalised radius 2.14; k1 = -0.24 alone
    # folds at 1.18 (imaged at 0.79), so part of the frame would see no ray.
    with pytest.raises(ConfigError, match=r"camera.k1: .* folds over"):
        CameraConfig(k1=-0.24)
    # A narrower pinhole (corners at 0.76) is fine with it, and so is adding k2.
    CameraConfig(hfov_deg=60.0, k1=-0.24)
    CameraConfig(k1=-0.24, k2=0.03)
    with pytest.raises(ConfigError, match=re.escape("camera.k1")):
        run_config({"camera.k1": -0.24})


# -- faults (sensor.faults) ----------------------------------------------------------------------


def test_faults_from_a_config_file(tmp_path: Path) -> None:
    from taunav.config.sensor import FaultKind, SensorFault  # noqa: PLC0415

    path = tmp_path / "faults.yaml"
    path.write_text(
        "sensor:\n"
        "  faults:\n"
        "    - {kind: blackout, at_s: 8.0, duration_s: 1.0}\n"
        "    - {kind: freeze, at_s: 14.0, duration_s: 0.5}\n"
        "    - {kind: exposure_step, at_s: 20.0, duration_s: 3.0, gain: 2.5}\n"
        "    - {kind: occlude_left, at_s: 26.0, duration_s: 2.0}\n"
        "    - {kind: occlude_right, at_s: 30.0, duration_s: 2.0}\n"
        "    - {kind: drop_burst, at_s: 34.0, duration_s: 0.5}\n"
    )
    config = apply_overrides(RunConfig(), load_overrides_file(path))
    faults = config.sensor.faults
    assert [f.kind for f in faults] == list(FaultKind)
    assert faults[2] == SensorFault(
        kind=FaultKind.EXPOSURE_STEP, at_s=20.0, duration_s=3.0, gain=2.5
    )
    assert faults[5].end_s == 34.5
    # The resolved effects carry them to the simulator, and they go back out as plain data.
    assert config.sensor.resolve().faults == faults
    assert config_to_dict(config)["sensor"]["faults"][0] == {
        "kind": "blackout", "at_s": 8.0, "duration_s": 1.0, "gain": None,
    }  # fmt: skip
    assert apply_overrides(RunConfig(), {"sensor": config_to_dict(config)["sensor"]}) == config


def test_faults_from_set() -> None:
    options = parse_set_options(["sensor.faults=[{kind: freeze, at_s: 2, duration_s: 0.5}]"])
    (fault,) = apply_overrides(RunConfig(), options).sensor.faults
    assert (fault.kind.value, fault.at_s, fault.duration_s, fault.gain) == (
        "freeze", 2.0, 0.5, None,
    )  # fmt: skip
    assert "sensor.faults" in config_keys(RunConfig())


@pytest.mark.parametrize(
    ("faults", "message"),
    [
        (
            [{"kind": "freeze", "at_s": 1, "duration_s": 1}] * 2
            + [{"kind": "freeze", "at_s": 1, "duration_s": 0}],
            "sensor.faults[2].duration_s: expected a finite number > 0, got 0.0",
        ),
        (
            [{"kind": "blakout", "at_s": 1, "duration_s": 1}],
            (
                "sensor.faults[0].kind: expected one of blackout, freeze, exposure_step, "
                "occlude_left, occlude_right, drop_burst, got 'blakout'; did you mean 'blackout'?"
            ),
        ),
        (
            [{"kind": "blackout", "at_s": -1, "duration_s": 1}],
            "sensor.faults[0].at_s: expected a finite number >= 0, got -1.0",
        ),
        (
            [{"kind": "blackout", "at_s": 1, "duration_s": 1, "gain": 2}],
            "sensor.faults[0].gain: only an exposure_step takes a gain, got 2.0 for blackout",
        ),
        (
            [{"kind": "exposure_step", "at_s": 1, "duration_s": 1}],
            "sensor.faults[0].gain: an exposure_step needs a gain > 0 (e.g. 2.5), got none",
        ),
        (
            [{"kind": "exposure_step", "at_s": 1, "duration_s": 1, "gain": 0}],
            "sensor.faults[0].gain: expected a finite number > 0, got 0.0",
        ),
        (
            [{"kind": "blackout", "at_s": 1, "duraton_s": 1}],
            (
                "unknown configuration key 'sensor.faults[0].duraton_s'; "
                "did you mean 'sensor.faults[0].duration_s'?"
            ),
        ),
        (
            [{"kind": "blackout", "at_s": 1}],
            "sensor.faults[0]: missing duration_s; expected SensorFault fields",
        ),
        ([3], "sensor.faults[0]: expected a mapping of SensorFault fields, got 3"),
        ({"kind": "blackout"}, "sensor.faults: expected a list"),
        (
            [{"kind": "blackout", "at_s": "soon", "duration_s": 1}],
            "sensor.faults[0].at_s: expected a finite number, got 'soon'",
        ),
    ],
)
def test_bad_faults_name_the_key(faults: object, message: str) -> None:
    with pytest.raises(ConfigError, match=f"^{re.escape(message)}"):
        apply_overrides(RunConfig(), {"sensor.faults": faults})


def test_faults_in_python() -> None:
    from taunav.config.sensor import FaultKind, SensorFault  # noqa: PLC0415

    fault = SensorFault(kind="occlude_left", at_s=1, duration_s=2)  # type: ignore[arg-type]
    assert fault.kind is FaultKind.OCCLUDE_LEFT
    assert isinstance(fault.at_s, float)
    config = SensorConfig(faults=[fault])  # type: ignore[arg-type]
    assert config.faults == (fault,)
    assert not config.resolve().ideal
    assert SensorConfig().resolve().ideal
    with pytest.raises(
        ConfigError, match=r"^sensor\.faults\[0\]: expected a SensorFault, got dict"
    ):
        SensorConfig(faults=({"kind": "freeze"},))  # type: ignore[arg-type]
