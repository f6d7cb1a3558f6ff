"""Validation of the controller configuration tree and its fit to the generic --set layer."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from taunav.config import (
    apply_overrides,
    config_keys,
    config_to_dict,
    parse_set_options,
    run_config,
)
from taunav.config.control import (
    ControllerConfig,
    LawsConfig,
    ObstacleConfig,
    ObstacleOffset,
    RecoveryConfig,
    SafetyConfig,
    SceneConfig,
    SingleWallSetpoint,
    SpaConfig,
    at_camera,
    at_speed,
)
from taunav.control.laws import Side
from taunav.errors import ConfigError


def test_defaults_follow_the_thesis_and_reference() -> None:
    config = ControllerConfig()
    assert (config.spa.alpha_s, config.spa.beta_s, config.spa.enabled) == (0.4, 0.25, True)
    assert (config.laws.kf, config.laws.km) == (0.2, 0.1)
    assert config.laws.kf_turn > config.laws.kf  # k'f > kf (ch. 8.2)
    assert config.laws.c_mode is SingleWallSetpoint.FIXED
    assert config.laws.yaw_rate_max_radps == 1.0
    # The reference's turn threshold, 3 s at its 1 m/s (3 m of corridor left), is 6 s at the
    # default 0.5 m/s; its obstacle threshold 2 s at 1 m/s is 1 m, lengthened to 1.75 m.
    assert (config.scene.turn_centre_tau_s, config.scene.obstacle_centre_tau_s) == (6.0, 3.5)


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: SpaConfig(alpha_s=0.0), r"SpaConfig\.alpha_s: expected a value in \(0, 60\]"),
        (lambda: SpaConfig(beta_s=-1.0), r"SpaConfig\.beta_s"),
        (lambda: SpaConfig(alpha_s=math.nan), r"SpaConfig\.alpha_s: expected a finite number"),
        (lambda: SpaConfig(enabled="yes"), r"SpaConfig\.enabled: expected true or false"),
        (lambda: SpaConfig(settle_s=0.5), r"SpaConfig\.settle_s: expected < alpha_s"),
        (lambda: SpaConfig(min_frames=0), r"SpaConfig\.min_frames: expected an integer"),
        (lambda: LawsConfig(kf=-0.1), r"LawsConfig\.kf: expected a value in \[0, 100\]"),
        (lambda: LawsConfig(km="0.1"), r"LawsConfig\.km: expected a number"),
        (lambda: LawsConfig(c_single_wall_s=0.0), r"LawsConfig\.c_single_wall_s"),
        (lambda: LawsConfig(c_min_s=5.0, c_max_s=2.0), r"LawsConfig\.c_min_s: expected <= c_max_s"),
        (lambda: LawsConfig(c_mode="sometimes"), r"LawsConfig\.c_mode: expected one of fixed"),
        (lambda: LawsConfig(yaw_rate_max_radps=0.0), r"LawsConfig\.yaw_rate_max_radps"),
        (
            lambda: SceneConfig(obstacle_balance_s=2.0),
            r"SceneConfig\.obstacle_balance_s: expected <= turn_imbalance_s",
        ),
        (lambda: SceneConfig(confirm_count=0), r"SceneConfig\.confirm_count"),
        (lambda: SafetyConfig(lost_timeout_s=0.0), r"SafetyConfig\.lost_timeout_s"),
        (lambda: ObstacleConfig(max_attempts=0), r"ObstacleConfig\.max_attempts"),
        (lambda: ObstacleConfig(default_side="up"), r"ObstacleConfig\.default_side"),
        (lambda: ControllerConfig(spa=LawsConfig()), r"ControllerConfig\.spa: expected SpaConfig"),
        (
            lambda: RecoveryConfig(creep_speed_mps=0.0),
            r"RecoveryConfig\.creep_speed_mps: .*\(0, 0\.5\]",
        ),
        (lambda: RecoveryConfig(creep_speed_mps=0.6), r"RecoveryConfig\.creep_speed_mps"),
        (lambda: RecoveryConfig(back_off_m=1.5), r"RecoveryConfig\.back_off_m: .*\[0, 1\]"),
        (lambda: RecoveryConfig(turn_rad=4.0), r"RecoveryConfig\.turn_rad"),
        (
            lambda: RecoveryConfig(max_attempts=0),
            r"RecoveryConfig\.max_attempts: expected an integer",
        ),
        (lambda: RecoveryConfig(confirm_count=0), r"RecoveryConfig\.confirm_count"),
        (lambda: RecoveryConfig(progress_m=0.0), r"RecoveryConfig\.progress_m"),
        (lambda: RecoveryConfig(enabled=1), r"RecoveryConfig\.enabled: expected true or false"),
        (
            lambda: ControllerConfig(recovery=SafetyConfig()),
            r"ControllerConfig\.recovery: expected RecoveryConfig",
        ),
    ],
)
def test_bad_values_name_field_and_range(make, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        make()


def test_enum_values_and_ints_are_accepted() -> None:
    laws = LawsConfig(c_mode="tau_at_switch", kf=1)  # type: ignore[arg-type]
    assert laws.c_mode is SingleWallSetpoint.TAU_AT_SWITCH
    assert isinstance(laws.kf, float)
    assert ObstacleConfig(offset="single_wall").offset is ObstacleOffset.SINGLE_WALL  # type: ignore[arg-type]
    assert ObstacleConfig(default_side="right").default_side is Side.RIGHT  # type: ignore[arg-type]


def test_recovery_defaults_and_keys() -> None:
    recovery = ControllerConfig().recovery
    assert recovery.enabled
    assert 0.1 <= recovery.creep_speed_mps <= 0.15
    assert (recovery.back_off_m, recovery.max_attempts, recovery.confirm_count) == (0.3, 3, 2)
    # Never creep or keep driving inside the obstacle manoeuvre's own emergency distance.
    assert recovery.stop_centre_tau_s >= ObstacleConfig().emergency_centre_tau_s
    keys = set(config_keys(ControllerConfig()))
    assert {"recovery.creep_speed_mps", "recovery.wait_s", "recovery.confirm_count"} <= keys
    config = apply_overrides(ControllerConfig(), {"recovery.creep_speed_mps": 0.1})
    assert config.recovery.creep_speed_mps == 0.1


def test_contract_keys_via_the_generic_layer() -> None:
    keys = config_keys(ControllerConfig())
    assert {"spa.alpha_s", "spa.beta_s", "spa.enabled", "laws.kf", "laws.c_mode"} <= set(keys)
    config = apply_overrides(
        ControllerConfig(),
        parse_set_options(
            ["spa.alpha_s=0.6", "spa.enabled=false", "laws.c_mode=tau_at_switch", "laws.km=0.3"]
        ),
    )
    assert config.spa.alpha_s == 0.6
    assert config.spa.enabled is False
    assert config.laws.c_mode is SingleWallSetpoint.TAU_AT_SWITCH
    assert config.laws.km == 0.3
    assert config_to_dict(config)["laws"]["c_mode"] == "tau_at_switch"
    with pytest.raises(ConfigError, match=r"spa: SpaConfig\.alpha_s: expected a value in"):
        apply_overrides(ControllerConfig(), {"spa.alpha_s": -1})
    # Long cycles are allowed: the lost timeout never fires while perception works.
    slow = apply_overrides(ControllerConfig(), {"spa.alpha_s": 2.0, "spa.beta_s": 1.0})
    assert slow.spa.alpha_s + slow.spa.beta_s > slow.safety.lost_timeout_s


def test_at_speed_scales_gains_saturation_and_set_point_linearly() -> None:
    # Gains for 0.5 m/s (the default reference). At 1 m/s a tau difference is half as large
    # for the same geometry, so the gains double to keep u the same per metre; the fixed
    # Single Wall set-point (2 s at 0.5 m/s, a distance) halves to 1 s; the yaw saturation
    # doubles (the same 0.5 m turning radius).
    base = ControllerConfig()
    fast = at_speed(base, 1.0)
    assert (fast.laws.kf, fast.laws.km) == (pytest.approx(0.4), pytest.approx(0.2))
    assert (fast.laws.kf_turn, fast.laws.km_turn) == (pytest.approx(2.6), pytest.approx(2.0))
    assert fast.laws.k_single_wall == pytest.approx(1.0)
    assert fast.laws.c_single_wall_s == pytest.approx(1.0)
    assert fast.laws.yaw_rate_max_radps == pytest.approx(2.0)
    assert fast.obstacle.offset_yaw_rate_radps == pytest.approx(2.0)
    # Imbalance thresholds are tau differences: half as large at twice the speed.
    assert fast.scene.turn_imbalance_s == pytest.approx(0.5)
    assert fast.scene.obstacle_balance_s == pytest.approx(0.25)
    assert fast.scene.turn_centre_tau_s == base.scene.turn_centre_tau_s  # seconds: kept
    slow = at_speed(base, 0.3)
    assert slow.laws.kf == pytest.approx(0.12)
    assert slow.laws.c_single_wall_s == pytest.approx(2.0 / 0.6)
    # Nothing scales at the reference speed, at speed 0, or with the reference switched off.
    assert at_speed(base, 0.5) is base
    assert at_speed(base, 0.0) is base
    off = replace(base, laws=replace(base.laws, reference_speed_mps=0.0))
    assert at_speed(off, 1.0) is off
    # The opening memory is a distance: 8 s at 0.5 m/s, 4 s at 1 m/s (4 m either way).
    assert fast.scene.opening_memory_s == pytest.approx(4.0)
    assert fast.scene.opening_jump_s == pytest.approx(1.0)


def test_at_camera_scales_side_tau_gains_and_thresholds() -> None:
    # A side region a fixed share of the image sees a wall d beside the path at
    # tau = d / (v tan(theta)), tan(theta) proportional to tan(hfov / 2): a 64 degree camera
    # reads tan(61 deg) / tan(32 deg) = 1.804 / 0.625 = 2.887 times the taus of the 122 degree
    # reference. Gains on side taus shrink by r = 0.3464, side-tau thresholds grow by 1 / r.
    base = ControllerConfig(camera_hfov_deg=64.0)
    narrow = at_camera(base)
    r = math.tan(math.radians(32.0)) / math.tan(math.radians(61.0))
    assert r == pytest.approx(0.3464, abs=1e-4)
    assert narrow.laws.kf == pytest.approx(0.2 * r)
    assert narrow.laws.km == pytest.approx(0.1 * r)
    assert narrow.laws.kf_turn == pytest.approx(1.3 * r)
    assert narrow.laws.k_single_wall == pytest.approx(0.5 * r)
    assert narrow.laws.c_single_wall_s == pytest.approx(2.0 / r)
    assert narrow.obstacle.k_offset == pytest.approx(1.0 * r)
    assert narrow.scene.turn_imbalance_s == pytest.approx(1.0 / r)
    assert narrow.scene.obstacle_balance_s == pytest.approx(0.5 / r)
    assert narrow.scene.obstacle_inner_ratio == pytest.approx(0.85 * r)
    # Times to what is ahead, the yaw limit and the opening jump are the same with any camera.
    assert narrow.scene.turn_centre_tau_s == base.scene.turn_centre_tau_s
    assert narrow.scene.corner_centre_tau_s == base.scene.corner_centre_tau_s
    assert narrow.scene.opening_jump_s == base.scene.opening_jump_s
    assert narrow.laws.yaw_rate_max_radps == base.laws.yaw_rate_max_radps
    # The reference camera, no camera given, or the reference off: unchanged.
    for same in (
        ControllerConfig(camera_hfov_deg=122.0),
        ControllerConfig(),
        replace(base, laws=replace(base.laws, reference_hfov_deg=0.0)),
        # A field of view from a focal length (CameraInfo) within rounding of the reference.
        ControllerConfig(camera_hfov_deg=122.0 + 1e-12),
    ):
        assert at_camera(same) is same
    # The run configuration hands its camera to the controller.
    assert run_config({"camera.hfov_deg": 90}).controller().camera_hfov_deg == 90.0
