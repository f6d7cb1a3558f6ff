"""The sensor section in the environment: make_from_config, profiles, shading, the lens."""

from __future__ import annotations

import re

import numpy as np
import pytest

from taunav.config import SensorProfile, parse_set_options, run_config
from taunav.errors import ConfigError
from taunav.sim.camera import CameraConfig
from taunav.sim.env import NavEnv, make, make_from_config, render_options
from taunav.sim.renderer import MipFilter, Renderer, RenderOptions
from taunav.sim.sensor import SensorConfig, SensorEffects
from taunav.sim.world import load_world

SMALL = {"camera.width_px": 188, "camera.height_px": 120}


def frames(env: NavEnv, *, seed: int, steps: int) -> list[np.ndarray]:
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, *_ = env.step((0.5, 0.1))
        out.append(obs)
    return out


def test_set_sensor_profile_reaches_the_environment() -> None:
    config = run_config({**SMALL, **parse_set_options(["sensor.profile=indoor"])})
    env = make_from_config("corridor", config)
    indoor = SensorConfig(profile=SensorProfile.INDOOR).resolve()
    assert env.sensor == indoor
    assert isinstance(env.renderer, Renderer)
    assert env.renderer.options.shading == indoor.shading
    assert env.renderer.options.shading_falloff_m == indoor.shading_falloff_m
    # Different frames from the ideal camera's, the same for the same seed.
    ideal = frames(make_from_config("corridor", run_config(SMALL)), seed=2, steps=12)
    first = frames(env, seed=2, steps=12)
    again = frames(make_from_config("corridor", config), seed=2, steps=12)
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
    assert not any(np.array_equal(a, b) for a, b in zip(first, ideal, strict=True))
    other = frames(make_from_config("corridor", config), seed=3, steps=12)
    assert not np.array_equal(first[5], other[5])


def test_make_from_config_takes_every_section() -> None:
    config = run_config(
        {
            **SMALL,
            "sim.mip_filter": "nearest",
            "sim.physics_hz": 240.0,
            "sim.time_limit_s": 5.0,
            "sensor.profile": "dim",
            "sensor.noise_std_gray": 2.0,
            "camera.focal_x_px": 90.0,
            "camera.k1": -0.24,
            "camera.k2": 0.05,
        }
    )
    env = make_from_config(load_world("corridor"), config)
    assert env.camera == config.camera
    assert env.time_limit_s == 5.0
    assert env.physics_dt_s <= 1 / 240
    assert env.sensor.noise_std_gray == 2.0
    assert env.sensor.vignetting == SensorConfig(profile=SensorProfile.DIM).resolve().vignetting
    renderer = env.renderer
    assert isinstance(renderer, Renderer)
    assert renderer.options.mip_filter is MipFilter.NEAREST
    assert renderer.lens is not None
    obs, _ = env.reset(seed=0)
    assert obs.shape == (120, 188)


def test_a_renderer_that_shades_otherwise_is_refused() -> None:
    world = load_world("corridor")
    camera = CameraConfig(width_px=188, height_px=120)
    flat = Renderer(world, camera)
    indoor = SensorConfig(profile=SensorProfile.INDOOR)
    with pytest.raises(ConfigError, match=re.escape("sensor.shading")):
        make(world, camera=camera, sensor=indoor, renderer=flat)
    shaded = Renderer(world, camera, options=render_options(indoor))
    make(world, camera=camera, sensor=indoor, renderer=shaded)
    config = run_config({**SMALL, "sensor.profile": "indoor"})
    with pytest.raises(ConfigError, match=re.escape("render_options(sensor)")):
        make_from_config(world, config, renderer=flat)
    assert make_from_config(world, config, renderer=shaded).renderer is shaded
    # The environment's own renderer shades as the sensor says.
    own = make(world, camera=camera, sensor=indoor).renderer
    assert isinstance(own, Renderer)
    assert own.options.shading == 0.5
    assert render_options(None) == RenderOptions()
    assert render_options(SensorEffects(shading=0.3), mip_filter=MipFilter.NEAREST) == (
        RenderOptions(shading=0.3, mip_filter=MipFilter.NEAREST)
    )


def fast_keys() -> dict[str, object]:
    return {**SMALL, "sensor.profile": "dim", "camera.rate_hz": 100.0}


def test_exposure_longer_than_a_frame_is_refused() -> None:
    # dim's 1/60 s is one frame period of the default 60 Hz camera, too long at 100 Hz.
    make_from_config("corridor", run_config({**SMALL, "sensor.profile": "dim"}))
    fast = run_config(fast_keys())
    with pytest.raises(ConfigError, match=re.escape("sensor.exposure_s")):
        make_from_config("corridor", fast)
    # An exposure override that fits the frame period is fine.
    shorter = run_config({**fast_keys(), "sensor.exposure_s": 0.01})
    assert make_from_config("corridor", shorter).sensor.exposure_s == 0.01


def test_ideal_sensor_reports_no_effect() -> None:
    env = make_from_config("corridor", run_config(SMALL))
    assert env.sensor == SensorEffects()
    assert env.sensor.ideal
