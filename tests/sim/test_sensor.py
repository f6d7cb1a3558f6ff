"""Sensor effects of taunav.sim.sensor: pins on flat images, determinism, validation.

Vignetting and gamma pins too; the profiles' numbers are tests/config/test_sensor.py's.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from taunav import ConfigError, InputError
from taunav.sim.camera import CameraConfig
from taunav.sim.sensor import (
    FrameEffects,
    Sensor,
    SensorConfig,
    SensorEffects,
    SensorProfile,
    apply_sensor_effects,
    average_exposure,
    draw_frame_effects,
    gamma_table,
    resolve_sensor,
    vignetting_gain,
)


def flat(gray: int, shape: tuple[int, int] = (120, 188)) -> np.ndarray:
    return np.full(shape, gray, dtype=np.uint8)


def test_defaults_are_off_and_pass_frames_through() -> None:
    config = SensorConfig()
    assert not config.enabled
    effects = draw_frame_effects(np.random.default_rng(0), config=config)
    assert effects == FrameEffects()
    image = np.arange(120 * 188, dtype=np.int64).reshape(120, 188).astype(np.uint8)
    out = apply_sensor_effects(image, effects, config=config)
    assert out.dtype == np.uint8
    np.testing.assert_array_equal(out, image)


def test_gain_pin_and_saturation() -> None:
    # 100 * 1.1 = 110 exactly after rounding; 250 * 1.1 = 275 saturates at 255.
    config = SensorConfig(gain_jitter=0.1)
    out = apply_sensor_effects(flat(100), FrameEffects(gain=1.1), config=config)
    assert np.all(out == 110)
    out = apply_sensor_effects(flat(250), FrameEffects(gain=1.1), config=config)
    assert np.all(out == 255)


def test_noise_has_the_configured_spread() -> None:
    # 200 x 200 samples of N(0, 8^2) around 128 (far from the clip at 0 and 255): the sample
    # standard deviation is within a few per cent of 8 (its standard error is 8 / sqrt(2 n)).
    config = SensorConfig(noise_std_gray=8.0)
    effects = draw_frame_effects(np.random.default_rng(3), config=config)
    out = apply_sensor_effects(flat(128, (200, 200)), effects, config=config).astype(float)
    assert out.std() == pytest.approx(8.0, rel=0.05)
    assert out.mean() == pytest.approx(128.0, abs=0.2)


def test_effects_are_deterministic_per_seed() -> None:
    config = SensorConfig(noise_std_gray=5.0, gain_jitter=0.05, drop_probability=0.2)

    def frames(seed: int) -> list[np.ndarray]:
        rng = np.random.default_rng(seed)
        out = []
        for _ in range(5):
            effects = draw_frame_effects(rng, config=config)
            out.append(apply_sensor_effects(flat(120), effects, config=config))
        return out

    for a, b in zip(frames(7), frames(7), strict=True):
        np.testing.assert_array_equal(a, b)
    assert any(not np.array_equal(a, b) for a, b in zip(frames(7), frames(8), strict=True))


def test_gain_jitter_is_lognormal_around_one() -> None:
    config = SensorConfig(gain_jitter=0.05)
    rng = np.random.default_rng(1)
    logs = [math.log(draw_frame_effects(rng, config=config).gain) for _ in range(2000)]
    # Mean 0 and spread 0.05 of log-gain; standard errors 0.0011 and 0.0008.
    assert np.mean(logs) == pytest.approx(0.0, abs=0.005)
    assert np.std(logs) == pytest.approx(0.05, rel=0.06)


def test_drop_rate_and_first_frame() -> None:
    config = SensorConfig(drop_probability=0.25)
    rng = np.random.default_rng(2)
    dropped = [draw_frame_effects(rng, config=config).dropped for _ in range(4000)]
    # Binomial(4000, 0.25): mean 1000, standard deviation 27.
    assert 880 < sum(dropped) < 1120
    # A frame that cannot be dropped consumes the same draws, so later frames do not shift.
    a, b = np.random.default_rng(5), np.random.default_rng(5)
    assert not any(draw_frame_effects(a, config=config, can_drop=False).dropped for _ in range(50))
    for _ in range(50):
        draw_frame_effects(b, config=config)
    assert a.random() == b.random()


def test_average_exposure_is_the_mean_of_renders() -> None:
    mean = average_exposure([flat(0), flat(255), flat(60)])
    assert mean.dtype == np.float32
    assert np.allclose(mean, 105.0)
    # A blurred mean of 127.5 rounds half to even: 128.
    out = apply_sensor_effects(
        average_exposure([flat(0), flat(255)]), FrameEffects(), config=SensorConfig()
    )
    assert out.dtype == np.uint8
    assert np.all(out == 128)


def test_average_exposure_rejects_bad_renders() -> None:
    with pytest.raises(InputError, match="1 to 257 renders"):
        average_exposure([])
    with pytest.raises(InputError, match="1 to 257 renders"):
        average_exposure([flat(0)] * 258)
    # 257 renders of 255 still sum exactly in uint16.
    assert np.all(average_exposure([flat(255)] * 257) == 255.0)
    with pytest.raises(InputError, match="renders\\[1\\]"):
        average_exposure([flat(0), flat(0, (10, 10))])
    with pytest.raises(InputError, match="uint8"):
        average_exposure([flat(0), np.zeros((120, 188), dtype=np.float32)])  # type: ignore[list-item]


def test_apply_rejects_non_finite_and_bad_shape() -> None:
    config = SensorConfig(noise_std_gray=1.0)
    bad = np.full((4, 4), np.nan)
    with pytest.raises(InputError, match="NaN"):
        apply_sensor_effects(bad, FrameEffects(noise_seed=1), config=config)
    with pytest.raises(InputError, match="shape"):
        apply_sensor_effects(np.zeros(5), FrameEffects(), config=config)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("noise_std_gray", -1.0),
        ("gain_jitter", math.nan),
        ("exposure_s", math.inf),
        ("blur_samples", 1),
        ("blur_samples", 2.5),
        ("drop_probability", 1.0),
    ],
)
def test_config_validation(field: str, value: float) -> None:
    with pytest.raises(ConfigError, match=field):
        SensorConfig(**{field: value})  # type: ignore[arg-type]


# -- vignetting and gamma ------------------------------------------------------------------------

#: Principal point on a pixel centre, so the centre pixel is exactly on the optical axis.
CENTRED = CameraConfig(
    width_px=201, height_px=121, focal_x_px=100.0, principal_x_px=100.0, principal_y_px=60.0
)


def test_vignetting_pin() -> None:
    # Documented: gain 1 - v (1 - c) / (1 - c_corner), c = 1 / (1 + rho^2)^2 (cos^4 of the
    # ray's angle); 1 on the axis, exactly 1 - v in the farthest corner.
    gain = vignetting_gain(CENTRED, 0.25)
    assert gain.shape == (121, 201)
    assert gain.dtype == np.float32
    assert gain[60, 100] == 1.0
    assert gain[0, 0] == pytest.approx(0.75, abs=1e-6)
    assert gain[-1, -1] == pytest.approx(0.75, abs=1e-6)
    assert gain.min() == pytest.approx(0.75, abs=1e-6)
    # Half-way out along the row: rho = 0.5, c = 1 / 1.25^2 = 0.64; corner rho^2 = 1 + 0.36.
    corner = 1.0 / (1.0 + 1.0 + 0.36) ** 2
    assert gain[60, 150] == pytest.approx(1.0 - 0.25 * (1.0 - 0.64) / (1.0 - corner), abs=1e-6)
    # Radially symmetric about the principal point, falling outwards.
    assert gain[60, 50] == gain[60, 150]
    assert np.all(np.diff(gain[60, 100:]) < 0.0)
    assert np.all(vignetting_gain(CENTRED, 0.0) == 1.0)
    # The default camera: the principal point between pixels, four equal corners.
    default = vignetting_gain(CameraConfig(), 0.4)
    assert default[[0, 0, -1, -1], [0, -1, 0, -1]] == pytest.approx([0.6] * 4, abs=1e-6)


def test_vignetting_is_applied_to_frames() -> None:
    sensor = Sensor(SensorConfig(vignetting=0.25), CENTRED)
    out = sensor.expose(flat(200, (121, 201)), FrameEffects())
    assert out[60, 100] == 200
    assert out[0, 0] == 150
    with pytest.raises(InputError, match="vignette"):
        apply_sensor_effects(
            flat(200, (121, 201)), FrameEffects(), config=SensorConfig(vignetting=0.25)
        )


def test_gamma_pin() -> None:
    # Encoding: 255 (v / 255)^(1 / gamma); 64 -> 255 * 0.25098^(1 / 2.2) = 136.4 -> 136.
    table = gamma_table(2.2)
    assert table.shape == (255 * 16 + 1,)
    assert (table[0], table[-1]) == (0, 255)
    config = SensorConfig(gamma=2.2)
    out = apply_sensor_effects(flat(64), FrameEffects(), config=config)
    assert np.all(out == round(255 * (64 / 255) ** (1 / 2.2)))
    assert np.all(apply_sensor_effects(flat(255), FrameEffects(), config=config) == 255)
    # Monotonic, and the identity at gamma 1 (the default passes frames through).
    assert np.all(np.diff(table.astype(int)) >= 0)
    assert np.array_equal(gamma_table(1.0)[::16], np.arange(256))


def test_sensor_stage_matches_the_functions() -> None:
    config = SensorConfig(profile=SensorProfile.INDOOR, gamma=2.2)
    sensor = Sensor(config, CENTRED)
    assert sensor.effects == config.resolve()
    assert sensor.vignette is not None
    image = np.random.default_rng(0).integers(0, 256, (121, 201), dtype=np.uint8)
    draws = sensor.draw(np.random.default_rng(4), can_drop=True)
    assert draws == draw_frame_effects(np.random.default_rng(4), config=config)
    expected = apply_sensor_effects(
        image, draws, config=config.resolve(), vignette=vignetting_gain(CENTRED, 0.25)
    )
    np.testing.assert_array_equal(sensor.expose(image, draws), expected)
    # All off: frames pass through unchanged.
    plain = Sensor(None, CENTRED)
    np.testing.assert_array_equal(plain.expose(image, FrameEffects()), image)


def test_resolve_sensor() -> None:
    assert resolve_sensor(None) == SensorEffects()
    effects = SensorEffects(noise_std_gray=1.0)
    assert resolve_sensor(effects) is effects
    assert resolve_sensor(SensorConfig(noise_std_gray=1.0)) == effects
    with pytest.raises(InputError, match="SensorConfig or SensorEffects"):
        resolve_sensor({"noise_std_gray": 1.0})  # type: ignore[arg-type]
