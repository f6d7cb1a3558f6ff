"""The TTT study's simulation (thesis 3.2.1): SPA timing, configuration, one-feature drive."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from taunav.errors import ConfigError
from taunav.experiments.reproduce.lagrangian.pooling import pool_sense_phases, relative_error
from taunav.experiments.reproduce.lagrangian.ttt import (
    SpaTiming,
    TttConfig,
    TttPath,
    TttRun,
    simulate_ttt,
    with_sense_phases,
)

#: The feature of ttt-single-feature: 3.85 m ahead of the start, which is at y = 0 heading +y.
FEATURE_Y_M = 3.85


def test_spa_timing_frames_and_ratio() -> None:
    # Thesis 3.2.1: alpha = 0.4 s, beta = 0.25 s; at 60 Hz that is 24 and 15 frames exactly.
    timing = SpaTiming()
    assert (timing.alpha_s, timing.beta_s) == (0.4, 0.25)
    assert timing.frames(60.0) == (24, 15)
    assert timing.ratio == pytest.approx(1.6)
    # 0.25 s at 30 Hz is 7.5 frames: a phase lasts until the first frame at or after its end.
    assert timing.frames(30.0) == (12, 8)
    # Shorter than a frame still lasts one frame.
    assert SpaTiming(alpha_s=0.001, beta_s=0.001).frames(60.0) == (1, 1)


@pytest.mark.parametrize(
    ("field", "value"),
    [("alpha_s", 0.0), ("beta_s", -0.1), ("alpha_s", math.nan), ("beta_s", True)],
)
def test_spa_timing_rejects_bad_durations(field: str, value: object) -> None:
    with pytest.raises(ConfigError, match=rf"SpaTiming\.{field}: expected a finite number > 0"):
        SpaTiming(**{field: value})  # type: ignore[arg-type]


def test_ttt_config_names_the_bad_field() -> None:
    with pytest.raises(ConfigError, match=r"TttConfig\.speed_mps"):
        TttConfig(speed_mps=0.0)
    with pytest.raises(ConfigError, match=r"TttConfig\.feature_m"):
        TttConfig(feature_m=(1.0, 2.0))  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"TttConfig\.trim_fraction: expected a fraction"):
        TttConfig(trim_fraction=0.5)
    with pytest.raises(ConfigError, match=r"TttConfig\.camera"):
        TttConfig(camera="mynt")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="expected a TttConfig"):
        simulate_ttt(TttPath.STRAIGHT, config="fast")  # type: ignore[arg-type]


SHORT = TttConfig(duration_s=1.3)  # two full 0.4 s + 0.25 s cycles at 60 Hz (78 fields)


@pytest.fixture(scope="module")
def straight() -> TttRun:
    return simulate_ttt(TttPath.STRAIGHT, config=SHORT)


@pytest.fixture(scope="module")
def right_spa() -> TttRun:
    return simulate_ttt(TttPath.RIGHT, spa=SpaTiming(), config=SHORT)


def test_straight_geometric_tau_is_exact(straight: TttRun) -> None:
    # Ideal unicycle at 0.5 m/s from y = 0 heading +y; the feature is 3.85 m ahead, so by
    # eq. 3.2 tau_g(t) = (3.85 - 0.5 t) / 0.5 = 7.7 - t, with frame k at t = k / 60.
    assert straight.size == 78
    np.testing.assert_allclose(straight.t_s, np.arange(1, 79) / 60.0, atol=1e-12)
    np.testing.assert_allclose(straight.geometric_tau_s, 7.7 - straight.t_s, atol=1e-9)
    np.testing.assert_allclose(straight.y_m, 0.5 * straight.t_s, atol=1e-9)
    assert np.all(straight.yaw_rate_radps == 0.0)
    assert np.all(straight.sense_index == -1)  # a continuous run pools nothing


def test_straight_perceived_tau_tracks_the_corner(straight: TttRun) -> None:
    # The real tracker follows the box corner: found near its projection in every frame, and
    # its per-frame |p| / |p_dot| within a few per cent of 7.7 - t (measured: 2.9 % median).
    assert np.all(np.isfinite(straight.perceived_tau_s))
    assert float(np.nanmax(straight.offset_px)) <= SHORT.gate_px
    errors = relative_error(straight.perceived_tau_s, straight.geometric_tau_s)
    assert float(np.median(errors)) < 0.08


def test_spa_path_turns_only_in_act_phases(right_spa: TttRun) -> None:
    # 24 straight sense steps, then 15 act steps at u (24 + 15) / 15 = -0.26 rad/s: after each
    # full cycle of 39 steps the heading has changed by u t = -0.1 * 39 / 60, as on the arc.
    sensing = right_spa.sense_index >= 0
    assert np.all(right_spa.yaw_rate_radps[sensing] == 0.0)
    np.testing.assert_allclose(right_spa.yaw_rate_radps[~sensing], -0.1 * 39 / 15, rtol=1e-12)
    assert sensing.tolist() == ([True] * 24 + [False] * 15) * 2
    assert right_spa.sense_index[sensing].tolist() == [0] * 24 + [1] * 24
    cycle_end = 38  # field index of frame 39
    assert right_spa.theta_rad[cycle_end] == pytest.approx(math.pi / 2 - 0.1 * 39 / 60, abs=1e-9)


def test_spa_removes_the_rotation_from_the_pooled_tau(right_spa: TttRun) -> None:
    continuous = simulate_ttt(TttPath.RIGHT, config=dataclasses.replace(SHORT, duration_s=0.4))
    before = float(
        np.median(relative_error(continuous.perceived_tau_s, continuous.geometric_tau_s))
    )
    pooled = pool_sense_phases(right_spa)
    after = relative_error(pooled.perceived_tau_s, pooled.geometric_tau_s)
    assert pooled.size == 2
    # Turning right at 0.1 rad/s the rotational flow dominates (measured: about 50 % error);
    # pooled over straight sense phases the error is a few per cent at most.
    assert before > 0.3
    assert float(np.max(after)) < 0.05


def test_straight_with_spa_is_the_continuous_run_relabelled(straight: TttRun) -> None:
    spa = SpaTiming(alpha_s=0.2, beta_s=0.1)
    simulated = simulate_ttt(TttPath.STRAIGHT, spa=spa, config=SHORT)
    relabelled = with_sense_phases(straight, spa, rate_hz=60.0)
    for name in ("t_s", "x_m", "y_m", "theta_rad", "geometric_tau_s", "perceived_tau_s"):
        np.testing.assert_array_equal(getattr(simulated, name), getattr(relabelled, name))
    np.testing.assert_array_equal(simulated.sense_index, relabelled.sense_index)
    assert relabelled.spa == spa
    # 12 sense fields then 6 act fields per cycle
    assert relabelled.sense_index[:18].tolist() == [0] * 12 + [-1] * 6


def test_with_sense_phases_refuses_a_turning_run(right_spa: TttRun) -> None:
    with pytest.raises(ConfigError, match="expected a straight run, got the right path"):
        with_sense_phases(right_spa, SpaTiming(), rate_hz=60.0)


def test_same_config_same_run() -> None:
    config = TttConfig(duration_s=0.3)
    a = simulate_ttt(TttPath.LEFT, config=config)
    b = simulate_ttt(TttPath.LEFT, config=config)
    np.testing.assert_array_equal(a.perceived_tau_s, b.perceived_tau_s)
    np.testing.assert_array_equal(a.theta_rad, b.theta_rad)
