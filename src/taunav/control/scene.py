"""Scene classification from region taus, with hysteresis (thesis ch. 8).

What each scene looks like in the five region taus (seconds, NaN = missing):

- corridor (8.1): both sides valid, the centre missing or large;
- turn (8.2): a sudden imbalance between the sides and a small centre tau (a wall ahead,
  of the order of seconds); the side with the larger taus is the open one;
- single wall (8.3): one side without any valid region;
- obstacle ahead (8.4): a small centre tau with balanced sides (or no sides at all);
- lost: no side region valid and nothing close ahead.

(``Scene.YIELD`` is the controller's wait for a moving object, not a classification.)

:func:`classify_scene` is the stateless classification of one perceive step;
:func:`update_scene` adds hysteresis through a small frozen :class:`SceneState` that the caller
passes in and gets back, so one noisy sense phase does not flip the mode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING, Final

from taunav.control.laws import BalancingForm, Side, balancing_form, single_wall_region
from taunav.errors import InputError

if TYPE_CHECKING:
    from taunav.config.control import SceneConfig
    from taunav.types import RoiTaus

__all__ = [
    "Scene",
    "SceneState",
    "classify_scene",
    "scene_applicable",
    "side_imbalance_s",
    "update_scene",
]


class Scene(Enum):
    """Scenes of ch. 8; ``.value`` is the mode name in trajectory.csv and metrics.json."""

    CORRIDOR = "corridor"
    TURN_LEFT = "turn_left"
    TURN_RIGHT = "turn_right"
    SINGLE_WALL_LEFT = "single_wall_left"
    SINGLE_WALL_RIGHT = "single_wall_right"
    OBSTACLE = "obstacle"
    LOST = "lost"
    #: Not a classification: the controller waits for an object moving into its path
    #: (:mod:`taunav.control.yielding`); classify_scene never returns it.
    YIELD = "yield"

    @property
    def side(self) -> Side | None:
        """The turn direction of a turn, the wall side of a single wall; else None."""
        return _SCENE_SIDE.get(self)


#: obstacle_inner_ratio at or above this switches the inner-region test off.
_NO_INNER_TEST: Final = 1000.0

_SCENE_SIDE = {
    Scene.TURN_LEFT: Side.LEFT,
    Scene.TURN_RIGHT: Side.RIGHT,
    Scene.SINGLE_WALL_LEFT: Side.LEFT,
    Scene.SINGLE_WALL_RIGHT: Side.RIGHT,
}


def side_imbalance_s(taus: RoiTaus) -> float | None:
    """Left-minus-right tau, seconds: outer pair if valid, else inner pair, else None.

    Positive means the left side is farther (more room on the left).
    """
    form = balancing_form(taus)
    if form in (BalancingForm.FOUR_REGION, BalancingForm.OUTER):
        return taus.far_left - taus.far_right
    if form is BalancingForm.INNER:
        return taus.left - taus.right
    return None


def _narrower_than_view(taus: RoiTaus, centre_s: float, ratio: float) -> bool:
    inner = [t for t in (taus.left, taus.right) if not math.isnan(t)]
    if not inner or ratio >= _NO_INNER_TEST:
        return True
    return centre_s <= ratio * min(inner)


def classify_scene(taus: RoiTaus, *, config: SceneConfig) -> Scene:  # noqa: PLR0911  # the rules
    """The scene one set of region taus shows (no memory; see :func:`update_scene`).

    Rules, in order:

    1. No region valid, or no side region and a centre tau above ``obstacle_centre_tau_s``
       (or missing): LOST. No side region but a centre tau at or below it: OBSTACLE.
    2. Exactly one side (far and inner region of that side) has a valid region: SINGLE_WALL
       on that side; but with a centre tau at or below ``turn_centre_tau_s`` (a wall ahead),
       TURN towards the side without regions (the opening of a turn).
    3. Both sides valid but no complete pair (e.g. only left and far_right): SINGLE_WALL on
       the side whose far region is valid (ch. 8.3 prefers the far region); but with a centre
       tau at or below ``turn_centre_tau_s``, TURN towards the side whose largest valid tau is
       larger by at least ``turn_imbalance_s``.
    4. Centre tau <= ``obstacle_centre_tau_s``, |imbalance| < ``obstacle_balance_s`` and the
       centre nearer than the view beside it (centre tau <= ``obstacle_inner_ratio`` x the
       smaller valid inner tau): OBSTACLE.
    5. Centre tau <= ``turn_centre_tau_s`` and |imbalance| >= ``turn_imbalance_s``: TURN
       towards the side with the larger taus.
    6. Otherwise CORRIDOR.

    Args:
        taus: Region taus of one perceive step, seconds, NaN = missing.
        config: Thresholds.
    """
    fl, lt, ce, rt, fr = taus.valid()
    left_ok = fl or lt
    right_ok = fr or rt
    centre_s = taus.centre if ce else math.inf
    if not (left_ok or right_ok):
        return Scene.OBSTACLE if centre_s <= config.obstacle_centre_tau_s else Scene.LOST
    # A wall ahead with one side incomplete is the approach to a turn whose opening empties
    # that side's regions (the far walls beyond an opening are too far, or too faint under
    # noise, to give taus); following the other wall as a single wall drives into the end
    # wall (l-turn under sensor.profile=indoor before this rule).
    near_ahead = centre_s <= config.turn_centre_tau_s
    if left_ok != right_ok:
        if near_ahead:
            return Scene.TURN_RIGHT if left_ok else Scene.TURN_LEFT
        return Scene.SINGLE_WALL_LEFT if left_ok else Scene.SINGLE_WALL_RIGHT
    imbalance_s = side_imbalance_s(taus)
    if imbalance_s is None:
        if near_ahead:
            room_s = max(t for t in (taus.far_left, taus.left) if not math.isnan(t)) - max(
                t for t in (taus.far_right, taus.right) if not math.isnan(t)
            )
            if abs(room_s) >= config.turn_imbalance_s:
                return Scene.TURN_LEFT if room_s > 0.0 else Scene.TURN_RIGHT
        return Scene.SINGLE_WALL_LEFT if fl else Scene.SINGLE_WALL_RIGHT
    if (
        centre_s <= config.obstacle_centre_tau_s
        and abs(imbalance_s) < config.obstacle_balance_s
        and _narrower_than_view(taus, centre_s, config.obstacle_inner_ratio)
    ):
        return Scene.OBSTACLE
    if centre_s <= config.turn_centre_tau_s and abs(imbalance_s) >= config.turn_imbalance_s:
        return Scene.TURN_LEFT if imbalance_s > 0.0 else Scene.TURN_RIGHT
    return Scene.CORRIDOR


def scene_applicable(scene: Scene, taus: RoiTaus) -> bool:
    """Whether the law of ``scene`` can be evaluated on ``taus`` (its regions are valid).

    The corridor needs a complete left/right pair, a single wall a region on its side; a turn,
    the obstacle manoeuvre and lost need nothing (a turn without a complete pair turns at the
    saturated yaw rate towards its side: its open side has no measurable room left).
    """
    if scene is Scene.CORRIDOR:
        return balancing_form(taus) is not BalancingForm.NONE
    if scene in (Scene.TURN_LEFT, Scene.TURN_RIGHT):
        return True
    side = scene.side
    if side is not None:  # the single walls; turns were handled above
        return single_wall_region(taus, side) is not None
    return True


@dataclass(frozen=True)
class SceneState:
    """Memory of the scene hysteresis.

    Attributes:
        mode: The scene the controller acts on.
        raw: The scene the latest taus showed (:func:`classify_scene`).
        candidate: A scene different from ``mode`` seen in the latest perceive steps.
        count: Consecutive perceive steps ``candidate`` has been seen, >= 0.
    """

    mode: Scene = Scene.LOST
    raw: Scene = Scene.LOST
    candidate: Scene = Scene.LOST
    count: int = 0

    def __post_init__(self) -> None:
        for name in ("mode", "raw", "candidate"):
            if not isinstance(getattr(self, name), Scene):
                msg = f"SceneState.{name}: expected a Scene, got {getattr(self, name)!r}"
                raise InputError(msg)
        if isinstance(self.count, bool) or not isinstance(self.count, int) or self.count < 0:
            msg = f"SceneState.count: expected an integer >= 0, got {self.count!r}"
            raise InputError(msg)


def update_scene(state: SceneState, taus: RoiTaus, *, config: SceneConfig) -> SceneState:
    """Advance the scene hysteresis by one perceive step.

    The mode switches to a new scene once it has been seen in ``config.confirm_count``
    (``config.obstacle_confirm_count`` for an obstacle) consecutive perceive steps; a different
    scene in between restarts the count. The switch is
    immediate when the current mode is LOST, when its law cannot be evaluated on ``taus``
    (:func:`scene_applicable`), or for a turn or obstacle whose centre tau is at or below
    ``config.urgent_centre_tau_s``.

    Args:
        state: The state returned by the previous call (``SceneState()`` to start).
        taus: Region taus of this perceive step, seconds.
        config: Thresholds and hysteresis.

    Returns:
        The new state; ``.mode`` is the scene to act on, ``.raw`` this step's classification.
    """
    raw = classify_scene(taus, config=config)
    if raw is state.mode:
        return SceneState(mode=raw, raw=raw, candidate=raw, count=0)
    urgent = (
        raw in (Scene.OBSTACLE, Scene.TURN_LEFT, Scene.TURN_RIGHT)
        and not math.isnan(taus.centre)
        and taus.centre <= config.urgent_centre_tau_s
    )
    immediate = state.mode is Scene.LOST or urgent or not scene_applicable(state.mode, taus)
    count = state.count + 1 if raw is state.candidate else 1
    needed = config.obstacle_confirm_count if raw is Scene.OBSTACLE else config.confirm_count
    if immediate or count >= needed:
        return SceneState(mode=raw, raw=raw, candidate=raw, count=0)
    return SceneState(mode=state.mode, raw=raw, candidate=raw, count=count)
