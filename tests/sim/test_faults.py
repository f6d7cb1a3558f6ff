"""Camera faults in the environment (sensor.faults): which frames they hit and what they do."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest

from taunav.config import run_config
from taunav.config.sensor import FaultKind, SensorFault, SensorProfile
from taunav.sim.env import make_from_config
from taunav.sim.faults import OCCLUDER_GRAY, active_faults
from taunav.sim.sensor import SensorConfig

SMALL = {"camera.width_px": 188, "camera.height_px": 120}
# 60 Hz: frame k has stamp k / 60, so a fault at 0.1 s for 0.05 s hits frames 6, 7 and 8
# (0.1 <= k / 60 < 0.15: 6 / 60 = 0.1 exactly, 9 / 60 = 0.15 is the end, not included).
AT_S, DURATION_S = 0.1, 0.05
HIT = (6, 7, 8)
STEPS = 12


def _fault(kind: FaultKind, **extra: Any) -> SensorFault:
    return SensorFault(kind=kind, at_s=AT_S, duration_s=DURATION_S, **extra)


def run(
    *faults: SensorFault, profile: SensorProfile = SensorProfile.IDEAL, seed: int = 1
) -> tuple[list[np.ndarray], list[dict[str, Any]]]:
    """Frames and infos of STEPS steps driving straight at 0.5 m/s (frame 0 = the reset)."""
    config = dataclasses.replace(
        run_config(SMALL), sensor=SensorConfig(profile=profile, faults=faults)
    )
    env = make_from_config("corridor", config)
    obs, info = env.reset(seed=seed)
    frames, infos = [obs], [info]
    for _ in range(STEPS):
        obs, _, _, info = env.step((0.5, 0.0))
        frames.append(obs)
        infos.append(info)
    return frames, infos


@pytest.fixture(scope="module")
def clean() -> tuple[list[np.ndarray], list[dict[str, Any]]]:
    return run()


def test_active_faults_by_stamp() -> None:
    faults = (
        _fault(FaultKind.BLACKOUT),
        SensorFault(kind=FaultKind.EXPOSURE_STEP, at_s=0.12, duration_s=1.0, gain=2.0),
        SensorFault(kind=FaultKind.EXPOSURE_STEP, at_s=0.0, duration_s=1.0, gain=1.5),
    )
    assert active_faults(faults, 6 / 60).kinds == (FaultKind.BLACKOUT, FaultKind.EXPOSURE_STEP)
    assert active_faults(faults, 6 / 60).gain == 1.5
    assert active_faults(faults, 8 / 60).gain == 3.0  # both steps: 2.0 x 1.5
    assert active_faults(faults, 9 / 60).kinds == (FaultKind.EXPOSURE_STEP,)  # blackout over
    assert not active_faults(faults, 2.0).any


def test_frames_outside_the_fault_are_the_clean_frames(clean: Any) -> None:
    for kind in FaultKind:
        extra = {"gain": 2.5} if kind is FaultKind.EXPOSURE_STEP else {}
        frames, infos = run(_fault(kind, **extra))
        for k in range(STEPS + 1):
            assert infos[k]["sensor_faults"] == ((kind.value,) if k in HIT else ())
            if k not in HIT:
                assert np.array_equal(frames[k], clean[0][k]), (kind, k)
            else:
                assert not np.array_equal(frames[k], clean[0][k]), (kind, k)


def test_blackout_and_occlusion_pixels(clean: Any) -> None:
    frames, _ = run(_fault(FaultKind.BLACKOUT))
    assert all(not frames[k].any() for k in HIT)  # the ideal camera's black frame: all zero
    half = 188 // 2
    left, _ = run(_fault(FaultKind.OCCLUDE_LEFT))
    right, _ = run(_fault(FaultKind.OCCLUDE_RIGHT))
    for k in HIT:
        assert (left[k][:, :half] == OCCLUDER_GRAY).all()
        assert np.array_equal(left[k][:, half:], clean[0][k][:, half:])
        assert (right[k][:, half:] == OCCLUDER_GRAY).all()
        assert np.array_equal(right[k][:, :half], clean[0][k][:, :half])


def test_exposure_step_multiplies_the_light(clean: Any) -> None:
    frames, _ = run(_fault(FaultKind.EXPOSURE_STEP, gain=2.5))
    for k in HIT:
        expected = np.rint(np.clip(clean[0][k].astype(np.float32) * np.float32(2.5), 0, 255))
        assert np.array_equal(frames[k], expected.astype(np.uint8))


def test_freeze_repeats_the_last_frame_with_new_stamps(clean: Any) -> None:
    frames, infos = run(_fault(FaultKind.FREEZE))
    for k in HIT:
        assert np.array_equal(frames[k], clean[0][5])  # frame 5: the last before the freeze
        assert not infos[k]["frame_dropped"]
        assert infos[k]["frame_stamp_s"] == infos[k]["stamp_s"] == k / 60


def test_drop_burst_delivers_no_frame(clean: Any) -> None:
    frames, infos = run(_fault(FaultKind.DROP_BURST))
    for k in HIT:
        assert infos[k]["frame_dropped"]
        assert infos[k]["frame_stamp_s"] == 5 / 60
        assert np.array_equal(frames[k], clean[0][5])
    assert not infos[9]["frame_dropped"]


def test_a_fault_at_reset_has_nothing_to_repeat(clean: Any) -> None:
    for kind in (FaultKind.FREEZE, FaultKind.DROP_BURST):
        frames, infos = run(SensorFault(kind=kind, at_s=0.0, duration_s=DURATION_S))
        assert np.array_equal(frames[0], clean[0][0])
        assert not infos[0]["frame_dropped"]
        assert np.array_equal(frames[1], clean[0][0])  # then it repeats the reset frame


def test_noisy_camera_faults_keep_the_noise_and_the_seed() -> None:
    indoor = SensorProfile.INDOOR
    clean, _ = run(profile=indoor)
    black, _ = run(_fault(FaultKind.BLACKOUT), profile=indoor)
    again, _ = run(_fault(FaultKind.BLACKOUT), profile=indoor)
    # Same seed, same frames; a dark frame of a noisy camera is noise around 0 (clipped), and
    # the draws go on as without the fault, so the frames after it are the clean ones.
    assert all(np.array_equal(a, b) for a, b in zip(black, again, strict=True))
    for k in HIT:
        assert black[k].any()
        assert float(black[k].mean()) < 5.0
    assert np.array_equal(black[9], clean[9])
    assert np.array_equal(black[12], clean[12])
