"""The simulator's gyro: true mean yaw rate + bias + seeded noise, deterministic per seed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taunav.config import run_config
from taunav.config.sensor import (
    JACKAL_GYRO_BIAS_RADPS,
    JACKAL_GYRO_NOISE_RADPS,
    SensorConfig,
    SensorEffects,
)
from taunav.errors import ConfigError
from taunav.sim.env import NavEnv, make_from_config
from taunav.sim.sensor import Gyro

SMALL = {"camera.width_px": 64, "camera.height_px": 40}
COMMAND = (0.4, 0.7)  # m/s, rad/s: a left turn while driving


def readings(env: NavEnv, *, seed: int, steps: int) -> tuple[list[float], list[float]]:
    """(true, gyro) yaw rates of the reset frame and ``steps`` frames."""
    _, info = env.reset(seed=seed)
    true, gyro = [info["true_yaw_rate_radps"]], [info["gyro_yaw_rate_radps"]]
    for _ in range(steps):
        _, _, _, info = env.step(COMMAND, render=False)
        true.append(info["true_yaw_rate_radps"])
        gyro.append(info["gyro_yaw_rate_radps"])
    return true, gyro


def env(**keys: object) -> NavEnv:
    return make_from_config("corridor", run_config({**SMALL, **keys}))


def test_defaults_are_a_jackals_gyro() -> None:
    effects = run_config().sensor.resolve()
    assert (effects.gyro_noise_radps, effects.gyro_bias_radps) == (0.005, 0.003)
    assert (JACKAL_GYRO_NOISE_RADPS, JACKAL_GYRO_BIAS_RADPS) == (0.005, 0.003)
    assert SensorEffects().gyro_noise_radps == 0.005  # not a frame effect: no profile's
    for profile in ("ideal", "indoor", "dim"):  # the gyro is not the camera's profile
        assert run_config({"sensor.profile": profile}).sensor.resolve().gyro_bias_radps == 0.003


def test_noiseless_gyro_reads_the_mean_heading_change_plus_bias() -> None:
    # With noise 0 the reading is exactly true + bias, and true is the heading change over the
    # frame period times the frame rate (the robot starts at rest and accelerates to 0.7 rad/s).
    nav = env(**{"sensor.gyro_noise_radps": 0.0, "sensor.gyro_bias_radps": -0.01})
    _, info = nav.reset(seed=1)
    assert info["true_yaw_rate_radps"] == 0.0
    assert info["gyro_yaw_rate_radps"] == pytest.approx(-0.01, abs=1e-15)
    before = info["theta_rad"]
    for _ in range(30):
        _, _, _, info = nav.step(COMMAND, render=False)
        expected = (info["theta_rad"] - before) * nav.camera.rate_hz
        before = info["theta_rad"]
        assert info["true_yaw_rate_radps"] == pytest.approx(expected, abs=1e-12)
        assert info["gyro_yaw_rate_radps"] == pytest.approx(expected - 0.01, abs=1e-12)
    assert info["true_yaw_rate_radps"] == pytest.approx(0.7, abs=1e-9)  # reached the command


def test_gyro_is_deterministic_per_seed_and_its_noise_has_its_spread() -> None:
    nav = env()
    true_a, gyro_a = readings(nav, seed=3, steps=400)
    _, gyro_b = readings(nav, seed=3, steps=400)
    assert gyro_a == gyro_b  # same seed, same readings, bit for bit
    _, gyro_c = readings(nav, seed=4, steps=400)
    assert gyro_a != gyro_c
    error = np.asarray(gyro_a) - np.asarray(true_a) - JACKAL_GYRO_BIAS_RADPS
    # 401 draws of N(0, 0.005^2): the sample std is within 10 % of 0.005 (about 3 sigma).
    assert np.std(error) == pytest.approx(JACKAL_GYRO_NOISE_RADPS, rel=0.1)
    assert abs(np.mean(error)) < 3 * JACKAL_GYRO_NOISE_RADPS / math.sqrt(401)


def test_gyro_changes_no_camera_frame() -> None:
    # The gyro draws from its own child Generator: its numbers change no frame of a noisy camera.
    keys = {"sensor.profile": "indoor"}
    first = env(**keys)
    second = env(**keys, **{"sensor.gyro_noise_radps": 0.05, "sensor.gyro_bias_radps": 0.0})
    for nav in (first, second):
        nav.reset(seed=2)
    for _ in range(5):
        a, *_ = first.step(COMMAND)
        b, *_ = second.step(COMMAND)
        assert np.array_equal(a, b)


def test_gyro_model_and_keys_are_checked() -> None:
    gyro = Gyro(SensorEffects(gyro_noise_radps=0.0, gyro_bias_radps=0.5))
    assert gyro.read(np.random.default_rng(0), 0.25) == 0.75
    with pytest.raises(ConfigError, match=r"sensor\.gyro_noise_radps"):
        run_config({"sensor.gyro_noise_radps": -0.001})
    with pytest.raises(ConfigError, match=r"sensor\.gyro_bias_radps"):
        SensorConfig(gyro_bias_radps=math.nan)
    with pytest.raises(ConfigError, match=r"sensor\.gyro_bias_radps"):
        SensorEffects(gyro_bias_radps=True)
