"""Choosing the motion primitive of a scene (CHOOSEACTION of thesis Algorithm 1).

:func:`choose_yaw_rate` maps a classified scene (:mod:`taunav.control.scene`) and its region
taus onto the law that acts on it (:mod:`taunav.control.laws`); :func:`single_wall_setpoint`
is the set-point the Single Wall law keeps from the moment it takes over (thesis 7.3). Pure:
no state, and no law ever sees a missing region.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from taunav.config.control import SingleWallSetpoint
from taunav.control.laws import (
    TAU_LIMIT_S,
    BalancingForm,
    balancing_form,
    saturate_yaw_rate,
    single_wall,
    single_wall_region,
    tau_balancing,
    turn_balancing,
)
from taunav.control.scene import Scene, scene_applicable

if TYPE_CHECKING:
    from taunav.config.control import LawsConfig
    from taunav.types import RoiTaus

__all__ = ["choose_yaw_rate", "single_wall_setpoint"]


def choose_yaw_rate(
    scene: Scene,
    taus: RoiTaus,
    *,
    laws: LawsConfig,
    c_single_wall_s: float | None = None,
    remembered: bool = False,
) -> float:
    """The motion primitive of ``scene`` applied to ``taus`` (CHOOSEACTION of Algorithm 1).

    CORRIDOR: Tau Balancing (eq. 6.4 or its two-region forms, ch. 8.1); TURN_*: the turn form
    with the turn gains (ch. 8.2), or without a complete pair the saturated yaw rate towards
    the turn's side; SINGLE_WALL_*: Single Wall (eq. 7.3 / 7.6) on the far region
    when valid (ch. 8.3); OBSTACLE and LOST: 0 (the obstacle manoeuvre is chosen elsewhere).
    A scene whose regions are missing also gives 0: no law ever sees a NaN.

    Args:
        scene: Mode to act on.
        taus: Region taus, seconds.
        laws: Gains, set-point and saturation.
        c_single_wall_s: Single Wall set-point, seconds; None = ``laws.c_single_wall_s``.
        remembered: A TURN towards a remembered opening (``SceneState.remembered``): the
            saturated yaw rate towards its side, since its taus show no side roomier.

    Returns:
        Saturated yaw rate, rad/s, positive = left.
    """
    if not scene_applicable(scene, taus):
        return 0.0
    u = 0.0
    if scene is Scene.CORRIDOR:
        u = tau_balancing(taus, kf=laws.kf, km=laws.km)
    elif scene in (Scene.TURN_LEFT, Scene.TURN_RIGHT):
        if remembered or balancing_form(taus) is BalancingForm.NONE:
            # The open side's regions are empty: k'f (tau_open - tau_wall) with an unbounded
            # tau_open saturates. A remembered opening is out of view: the same.
            sign = 1.0 if scene is Scene.TURN_LEFT else -1.0
            u = sign * laws.yaw_rate_max_radps
        else:
            u = turn_balancing(taus, kf_turn=laws.kf_turn, km_turn=laws.km_turn)
    elif scene in (Scene.SINGLE_WALL_LEFT, Scene.SINGLE_WALL_RIGHT) and scene.side is not None:
        c_s = laws.c_single_wall_s if c_single_wall_s is None else c_single_wall_s
        u = single_wall(taus, side=scene.side, k=laws.k_single_wall, c_s=c_s)
    return saturate_yaw_rate(u, max_radps=laws.yaw_rate_max_radps)


def single_wall_setpoint(mode: Scene, taus: RoiTaus, *, laws: LawsConfig) -> float:
    """The Single Wall set-point c for a switch into ``mode`` at ``taus`` (thesis 7.3).

    FIXED: ``laws.c_single_wall_s``. TAU_AT_SWITCH: the tau at the switch of the region the
    law reads on the wall's side (far, else inner: ``single_wall_region``), clamped to
    +-TAU_LIMIT_S and then to ``[c_min_s, c_max_s]``; the fixed set-point when ``mode`` has no
    side or both its regions are missing.

    Args:
        mode: The scene switched into (SINGLE_WALL_LEFT or SINGLE_WALL_RIGHT).
        taus: Region taus at the switch, seconds.
        laws: Set-point mode, fixed set-point and clamps.

    Returns:
        The set-point, seconds, > 0.
    """
    side = mode.side
    region = None if side is None else single_wall_region(taus, side)
    if laws.c_mode is SingleWallSetpoint.FIXED or region is None:
        return laws.c_single_wall_s
    tau_s = min(TAU_LIMIT_S, max(-TAU_LIMIT_S, float(getattr(taus, region))))
    return min(laws.c_max_s, max(laws.c_min_s, tau_s))
