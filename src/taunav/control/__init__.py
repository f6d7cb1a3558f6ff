"""Control: motion primitives, scene classification and the Sense-Perceive-Act controller.

Pure code: region taus in, velocity commands out, on an explicit clock (thesis ch. 3, 6-8).

- :mod:`taunav.control.laws`: Tau Balancing (eq. 6.4 and its two-region forms), Single Wall
  (eqs. 7.3, 7.6), the turn form (ch. 8.2), saturation.
- :mod:`taunav.control.scene`: corridor / turn / single wall / obstacle / lost, with hysteresis.
- :mod:`taunav.control.obstacle`: the obstacle-ahead manoeuvre (ch. 8.4, fig. 8.16).
- :mod:`taunav.control.centre`: is the centre tau a surface ahead or sensor noise?
- :mod:`taunav.control.recovery`: leaving a stop (wait, creep, back off, turn) or declaring
  the way blocked.
- :mod:`taunav.control.choose`: the law a scene acts on (CHOOSEACTION of Algorithm 1).
- :mod:`taunav.control.outputs`: what the controller pools and what it gives (ControlOutput).
- :mod:`taunav.control.spa`: Algorithm 1, and a continuous mode for comparison.
- :mod:`taunav.config.control`: the configuration tree ``ControllerConfig``.
"""

from __future__ import annotations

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
    at_speed,
)
from taunav.control.centre import CentreTrack, centre_confirmed, update_centre_track
from taunav.control.choose import choose_yaw_rate
from taunav.control.laws import (
    BalancingForm,
    Side,
    balancing_form,
    saturate_speed,
    saturate_yaw_rate,
    single_wall,
    single_wall_left,
    single_wall_region,
    single_wall_right,
    tau_balancing,
    turn_balancing,
)
from taunav.control.obstacle import (
    ObstacleAction,
    ObstacleDecision,
    ObstaclePhase,
    ObstacleState,
    choose_free_side,
    roomier_side,
    step_obstacle,
)
from taunav.control.outputs import ControlOutput, Phase, PooledSample, TauPool
from taunav.control.recovery import (
    RecoveryDecision,
    RecoveryPhase,
    RecoveryState,
    StopReason,
    attempt_s,
    step_recovery,
    worst_case_s,
)
from taunav.control.scene import (
    Scene,
    SceneState,
    classify_scene,
    scene_applicable,
    side_imbalance_s,
    update_scene,
)
from taunav.control.spa import SpaController

__all__ = [
    "BalancingForm",
    "CentreTrack",
    "ControlOutput",
    "ControllerConfig",
    "LawsConfig",
    "ObstacleAction",
    "ObstacleConfig",
    "ObstacleDecision",
    "ObstacleOffset",
    "ObstaclePhase",
    "ObstacleState",
    "Phase",
    "PooledSample",
    "RecoveryConfig",
    "RecoveryDecision",
    "RecoveryPhase",
    "RecoveryState",
    "SafetyConfig",
    "Scene",
    "SceneConfig",
    "SceneState",
    "Side",
    "SingleWallSetpoint",
    "SpaConfig",
    "SpaController",
    "StopReason",
    "TauPool",
    "at_speed",
    "attempt_s",
    "balancing_form",
    "centre_confirmed",
    "choose_free_side",
    "choose_yaw_rate",
    "classify_scene",
    "roomier_side",
    "saturate_speed",
    "saturate_yaw_rate",
    "scene_applicable",
    "side_imbalance_s",
    "single_wall",
    "single_wall_left",
    "single_wall_region",
    "single_wall_right",
    "step_obstacle",
    "step_recovery",
    "tau_balancing",
    "turn_balancing",
    "update_centre_track",
    "update_scene",
    "worst_case_s",
]
