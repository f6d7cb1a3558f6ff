"""Runs with the sensor section: --set sensor.profile reaches the episode; a lens is undistorted.

The controller is not expected to cope with the indoor profile yet: these tests pin what
reaches the simulator and the pipeline, and that a run stays reproducible, not its outcome.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest

from taunav.config import parse_set_options, run_config
from taunav.errors import ConfigError
from taunav.experiments import episode as episode_module
from taunav.experiments.episode import run_episode
from taunav.experiments.sweep.parse import sweep_spec_from_dict
from taunav.perception.accumulate import TauAccumulator
from taunav.perception.intrinsics import CameraIntrinsics
from taunav.pipeline import Pipeline
from taunav.sim.camera import camera_intrinsics
from taunav.sim.env import make_from_config

if TYPE_CHECKING:
    from pathlib import Path

SHORT = {"camera.width_px": 188, "camera.height_px": 120, "sim.time_limit_s": 3.0}


def trajectory_csv(tmp_path: Path, name: str, overrides: dict[str, Any]) -> str:
    out = tmp_path / name
    run_episode("corridor", seed=1, config=run_config(overrides), out_dir=out, plots=False)
    return (out / "trajectory.csv").read_text(encoding="utf-8")


def test_set_sensor_profile_indoor_changes_the_run_reproducibly(tmp_path: Path) -> None:
    indoor = {**SHORT, **parse_set_options(["sensor.profile=indoor"])}
    first = trajectory_csv(tmp_path, "a", indoor)
    second = trajectory_csv(tmp_path, "b", indoor)
    ideal = trajectory_csv(tmp_path, "ideal", SHORT)
    assert first == second  # same seed, same run, bit for bit
    assert first != ideal
    # Same start, different perception: the start rows agree, the taus do not.
    assert first.splitlines()[1].split(",")[:4] == ideal.splitlines()[1].split(",")[:4]
    config = (tmp_path / "a" / "config.json").read_text(encoding="utf-8")
    assert '"profile": "indoor"' in config


def test_a_distorted_camera_gives_the_pipeline_its_calibration(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    made: list[tuple[bool, CameraIntrinsics | None]] = []

    class Recording(Pipeline):
        def __init__(self, config: Any = None, *, intrinsics: Any = None) -> None:
            made.append((config.undistort, intrinsics))
            super().__init__(config, intrinsics=intrinsics)

    monkeypatch.setattr(episode_module, "Pipeline", Recording)
    lens = {**SHORT, "sim.time_limit_s": 0.5, "camera.k1": -0.24, "camera.k2": 0.05,
            "camera.focal_x_px": 90.0}  # fmt: skip
    run_episode("corridor", config=run_config(lens))
    run_episode("corridor", config=run_config({**SHORT, "sim.time_limit_s": 0.5}))
    (undistort, intrinsics), (plain_undistort, plain) = made
    assert undistort
    assert intrinsics == CameraIntrinsics(
        width=188, height=120, fx=90.0, fy=90.0, cx=93.5, cy=59.5,
        distortion=(-0.24, 0.05, 0.0, 0.0),
    )  # fmt: skip
    assert not plain_undistort
    assert plain is None


def region_taus(overrides: dict[str, Any], *, undistort: bool) -> np.ndarray:
    """Pooled region taus of three 24-frame windows driving straight up the corridor."""
    config = run_config({"camera.width_px": 376, "camera.height_px": 240, **overrides})
    env = make_from_config("corridor", config)
    intrinsics = camera_intrinsics(config.camera) if config.camera.has_distortion else None
    pipeline = Pipeline(config.pipeline(undistort=undistort), intrinsics=intrinsics)
    pool = TauAccumulator(pipeline.layout, config=config.tau)
    obs, info = env.reset(seed=0)
    pipeline.sense(obs, info["stamp_s"])
    windows = []
    for k in range(1, 97):
        obs, _, _, info = env.step((0.5, 0.0))
        _, taus = pipeline.sense(obs, info["stamp_s"])
        if k > 24 and taus is not None:  # the first window lets the tracker settle
            pool.add(taus.samples)
        if k > 24 and k % 24 == 0:
            result = pool.result()
            windows.append([result.far_left, result.left, result.right, result.far_right])
            pool.reset()
    return np.asarray(windows)


def test_undistorted_taus_of_a_barrel_lens_match_the_pinhole_run() -> None:
    # A MYNT-like calibration (fx = 360 px at 752 wide, k1 = -0.24, k2 = 0.05: about 111 deg
    # seen) against the same pinhole without distortion, both driving the same path. With the
    # calibration the pipeline undistorts the features and the side regions' taus stay within
    # a few per cent of the pinhole's; without undistortion they are off by far more.
    pinhole = {"camera.focal_x_px": 180.0}
    lens = {**pinhole, "camera.k1": -0.24, "camera.k2": 0.05}
    ideal = region_taus(pinhole, undistort=False)
    undistorted = region_taus(lens, undistort=True)
    raw = region_taus(lens, undistort=False)
    assert ideal.shape == (3, 4)
    assert np.all(np.isfinite(ideal))
    error = np.abs(undistorted / ideal - 1.0)
    raw_error = np.abs(raw / ideal - 1.0)
    assert float(np.median(error)) < 0.04, error
    assert float(error.max()) < 0.12, error
    assert float(np.median(raw_error)) > 2.0 * float(np.median(error)), raw_error


def test_sweeps_take_sensor_keys() -> None:
    spec = sweep_spec_from_dict(
        {
            "worlds": ["corridor"],
            "seeds": 1,
            "config": {"sensor": {"noise_std_gray": 2}},
            "grid": {
                "sensor.profile": ["ideal", "indoor", "dim"],
                "sensor.vignetting": [None, 0.1],
            },
        }
    )
    effects = [run_config(dict(task.overrides)).sensor.resolve() for task in spec.tasks()]
    assert len(effects) == 6
    assert {e.noise_std_gray for e in effects} == {2.0}
    assert [e.vignetting for e in effects] == [0.0, 0.1, 0.25, 0.1, 0.4, 0.1]
    with pytest.raises(ConfigError, match=re.escape("sensor.vignetting")):
        sweep_spec_from_dict(
            {"worlds": ["corridor"], "seeds": 1, "grid": {"sensor.vignetting": [0.1, 1.5]}}
        )
