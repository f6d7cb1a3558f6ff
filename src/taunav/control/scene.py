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

from taunav.config.control import NO_INNER_TEST
from taunav.control.laws import BalancingForm, Side, balancing_form, single_wall_region
from taunav.errors import InputError
from taunav.types import RoiTaus

if TYPE_CHECKING:
    from collections.abc import Sequence

    from taunav.config.control import SceneConfig

__all__ = [
    "Scene",
    "SceneState",
    "classify_scene",
    "opened_side",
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


#: Earlier perceive steps an opening is measured against (:func:`opened_side`): about 2 s of
#: the default cycle, long enough for a far region's gradual rise past a wall's end.
OPENING_STEPS: Final = 3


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
    if not inner or ratio >= NO_INNER_TEST:
        return True
    return centre_s <= ratio * min(inner)


def opened_side(history: Sequence[RoiTaus], taus: RoiTaus, *, jump_s: float) -> Side | None:
    """The side seen to open over the last perceive steps, if exactly one did.

    A side opens when its far region's tau is at least ``jump_s`` above its smallest valid
    value in ``history`` (the earlier steps, oldest first: the wall beside the robot ended and
    the region sees past it; a gradual rise over a few steps counts), or its far region was
    valid in the latest of ``history`` and is missing now.
    """
    opened = []
    for side, name in ((Side.LEFT, "far_left"), (Side.RIGHT, "far_right")):
        before = [getattr(t, name) for t in history if not math.isnan(getattr(t, name))]
        if not before:
            continue
        now_s = getattr(taus, name)
        lost = math.isnan(now_s) and not math.isnan(getattr(history[-1], name))
        if lost or now_s - min(before) >= jump_s:
            opened.append(side)
    return opened[0] if len(opened) == 1 else None


def _wall_across(taus: RoiTaus, centre_s: float, config: SceneConfig) -> bool:
    """Whether the whole view is one near surface: a wall across the path.

    The centre at or below ``corner_centre_tau_s`` and every valid side region within a
    factor ``wall_across_ratio`` of it, either way (a surface facing the camera has one tau
    everywhere; walls beside the path read much nearer than a far centre, so a phantom low
    centre in a corridor is no wall across); or, with the centre missing (a wall that close
    may show it too few features), every valid side region at or below
    ``corner_centre_tau_s`` and within that factor of the others.
    """
    sides = [t for t in (taus.far_left, taus.left, taus.right, taus.far_right) if not math.isnan(t)]
    if not sides:
        return False
    ratio = config.wall_across_ratio
    if math.isinf(centre_s):
        return max(sides) <= config.corner_centre_tau_s and min(sides) * ratio >= max(sides)
    return (
        centre_s <= config.corner_centre_tau_s
        and max(sides) <= ratio * centre_s
        and min(sides) * ratio >= centre_s
    )


def _vanished(previous: RoiTaus | None, *, left: bool) -> bool:
    """Whether the previous perceive step saw both regions of a side that is now empty."""
    if previous is None:
        return False
    fl, lt, _, rt, fr = previous.valid()
    return (fl and lt) if left else (fr and rt)


def classify_scene(  # noqa: PLR0911  # the rules
    taus: RoiTaus,
    *,
    config: SceneConfig,
    previous: RoiTaus | None = None,
    opened: Side | None = None,
) -> Scene:
    """The scene one set of region taus shows (see :func:`update_scene` for the memory).

    Rules, in order:

    1. No region valid, or no side region and a centre tau above ``obstacle_centre_tau_s``
       (or missing): LOST. No side region but a centre tau at or below it: OBSTACLE.
    2. Exactly one side (far and inner region of that side) has a valid region: SINGLE_WALL
       on that side; but with a centre tau at or below ``turn_centre_tau_s`` (a wall ahead),
       TURN towards the side without regions (the opening of a turn). Unless that side
       *vanished*: ``previous`` (the last perceive step) had both its regions valid. An
       opening empties a side region by region, the inner one (looking further ahead) first,
       over a metre or more of travel; a side that goes from two valid regions to none in one
       perceive step went out of view (half the lens covered, sensor fault ``occlude_*``).
       Then the turn goes by ``previous``'s imbalance when it is at least
       ``turn_imbalance_s``, else the scene is SINGLE_WALL on the side still seen.
    3. Both sides valid but no complete pair (e.g. only left and far_right): SINGLE_WALL on
       the side whose far region is valid (ch. 8.3 prefers the far region); but with a centre
       tau at or below ``turn_centre_tau_s``, TURN towards the side whose largest valid tau is
       larger by at least ``turn_imbalance_s``.
    4. Centre tau <= ``obstacle_centre_tau_s``, |imbalance| < ``obstacle_balance_s`` and the
       centre nearer than the view beside it (centre tau <= ``obstacle_inner_ratio`` x the
       smaller valid inner tau): OBSTACLE.
    5. Centre tau <= ``turn_centre_tau_s`` and |imbalance| >= ``turn_imbalance_s``: TURN
       towards the side with the larger taus.
    6. A wall across the whole view (centre tau <= ``corner_centre_tau_s``, every valid side
       region within a factor ``wall_across_ratio`` of it; or, the centre missing, the sides
       within that factor of each other and within ``corner_centre_tau_s``) with a remembered
       opening (``opened``): TURN towards it. A bend sharper than the camera's view shows no
       opening at its corner, only the wall beyond; the side opened earlier, when the wall
       beside the robot ended (:func:`opened_side`).
    7. Otherwise CORRIDOR.

    Args:
        taus: Region taus of one perceive step, seconds, NaN = missing.
        config: Thresholds.
        previous: The region taus of the perceive step before (rule 2's vanished side);
            None = unknown.
        opened: The side remembered to have opened (rule 6); None = none.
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
        single = Scene.SINGLE_WALL_LEFT if left_ok else Scene.SINGLE_WALL_RIGHT
        if not near_ahead:
            return single
        if previous is not None and _vanished(previous, left=right_ok):
            before_s = side_imbalance_s(previous)
            if before_s is None or abs(before_s) < config.turn_imbalance_s:
                return single
            return Scene.TURN_LEFT if before_s > 0.0 else Scene.TURN_RIGHT
        return Scene.TURN_RIGHT if left_ok else Scene.TURN_LEFT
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
    if opened is not None and _wall_across(taus, centre_s, config):
        return Scene.TURN_LEFT if opened is Side.LEFT else Scene.TURN_RIGHT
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
        taus: The region taus of the latest perceive step (``previous`` of the next
            :func:`classify_scene`); None before the first.
        history: The region taus of up to :data:`OPENING_STEPS` latest perceive steps, oldest
            first (the last is ``taus``); kept only with ``opening_memory_s`` > 0.
        opened: The side last seen to open (:func:`opened_side`), None = none yet.
        opened_s: Stamp of the taus that showed it, seconds.
        remembered: The mode is a turn towards the remembered opening (rule 6 of
            :func:`classify_scene`): its taus show no side roomier, so the turn law would not
            turn; the controller turns in place by ``corner_turn_rad`` at the saturated rate.
    """

    mode: Scene = Scene.LOST
    raw: Scene = Scene.LOST
    candidate: Scene = Scene.LOST
    count: int = 0
    taus: RoiTaus | None = None
    history: tuple[RoiTaus, ...] = ()
    opened: Side | None = None
    opened_s: float = 0.0
    remembered: bool = False

    def __post_init__(self) -> None:
        for name in ("mode", "raw", "candidate"):
            if not isinstance(getattr(self, name), Scene):
                msg = f"SceneState.{name}: expected a Scene, got {getattr(self, name)!r}"
                raise InputError(msg)
        if isinstance(self.count, bool) or not isinstance(self.count, int) or self.count < 0:
            msg = f"SceneState.count: expected an integer >= 0, got {self.count!r}"
            raise InputError(msg)
        opened: object = self.opened  # typed objects: callers may pass anything at run time
        remembered: object = self.remembered
        if opened is not None and not isinstance(opened, Side):
            msg = f"SceneState.opened: expected a Side or None, got {opened!r}"
            raise InputError(msg)
        if not math.isfinite(self.opened_s) or not isinstance(remembered, bool):
            msg = (
                "SceneState: expected a finite opened_s and a bool remembered, got "
                f"{self.opened_s!r}, {remembered!r}"
            )
            raise InputError(msg)
        given: object = self.taus
        if given is not None and not isinstance(given, RoiTaus):
            msg = f"SceneState.taus: expected RoiTaus or None, got {type(given).__name__}"
            raise InputError(msg)


def update_scene(state: SceneState, taus: RoiTaus, *, config: SceneConfig) -> SceneState:
    """Advance the scene hysteresis by one perceive step.

    The mode switches to a new scene once it has been seen in ``config.confirm_count``
    (``config.obstacle_confirm_count`` for an obstacle) consecutive perceive steps; a different
    scene in between restarts the count. The switch is
    immediate when the current mode is LOST, when its law cannot be evaluated on ``taus``
    (:func:`scene_applicable`), or for a turn or obstacle whose centre tau is at or below
    ``config.urgent_centre_tau_s``.

    With ``config.opening_memory_s`` > 0 the state also remembers the side last seen to open
    (:func:`opened_side` between the last :data:`OPENING_STEPS` perceive steps' taus and these),
    and a CORRIDOR
    classification within that time of it is classified again with the remembered side
    (rule 6 of :func:`classify_scene`); a turn that rule gives is adopted at once.

    Args:
        state: The state returned by the previous call (``SceneState()`` to start).
        taus: Region taus of this perceive step, seconds.
        config: Thresholds and hysteresis.

    Returns:
        The new state; ``.mode`` is the scene to act on, ``.raw`` this step's classification.
    """
    opened, opened_s = state.opened, state.opened_s
    history: tuple[RoiTaus, ...] = ()
    if config.opening_memory_s > 0.0:
        if state.history:
            side = opened_side(state.history, taus, jump_s=config.opening_jump_s)
            if side is not None:
                opened, opened_s = side, taus.stamp_s
        history = (*state.history, taus)[-OPENING_STEPS:]
    recent = (
        opened
        if opened is not None and taus.stamp_s - opened_s <= config.opening_memory_s
        else None
    )
    raw = classify_scene(taus, config=config, previous=state.taus)
    remembered = False
    if recent is not None and raw is Scene.CORRIDOR:
        raw = classify_scene(taus, config=config, previous=state.taus, opened=recent)
        remembered = raw is not Scene.CORRIDOR

    def state_of(mode: Scene, count: int, *, remembered: bool = False) -> SceneState:
        return SceneState(
            mode=mode, raw=raw, candidate=raw, count=count, taus=taus, history=history,
            opened=opened, opened_s=opened_s, remembered=remembered,
        )  # fmt: skip

    if raw is state.mode:
        return state_of(raw, 0, remembered=remembered)
    urgent = (
        raw in (Scene.OBSTACLE, Scene.TURN_LEFT, Scene.TURN_RIGHT)
        and not math.isnan(taus.centre)
        and taus.centre <= config.urgent_centre_tau_s
    )
    # A remembered opening with the wall across the path is adopted at once: the wall is near
    # (corner_centre_tau_s) and the evidence was gathered before, not in this noisy step.
    immediate = (
        state.mode is Scene.LOST or urgent or remembered or not scene_applicable(state.mode, taus)
    )
    count = state.count + 1 if raw is state.candidate else 1
    needed = config.obstacle_confirm_count if raw is Scene.OBSTACLE else config.confirm_count
    if immediate or count >= needed:
        return state_of(raw, 0, remembered=remembered)
    return state_of(state.mode, count)
