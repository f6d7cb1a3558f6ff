"""Yielding to an object that moves into the path: wait at rest until it has gone by.

The cue (``FrameSamples.approaching``, counted by the tau stage): features whose flow points
towards the principal point. A static surface seen by a camera that drives straight flows
away from the focus of expansion, so such a feature is something moving on its own, coming
towards the line of sight: a pedestrian or a trolley crossing ahead, an object coming
head-on slightly off-axis. Only the path regions count (:data:`PATH_REGIONS`).

States: ``IDLE --cue--> WAIT --clear_s without the cue--> IDLE`` (resume: a fresh sense
phase), ``WAIT --max_wait_s--> IDLE`` (give up: the normal cycle, the cue ignored for
``cooldown_s``).

- IDLE: the controller tallies the cue over the frames a sense phase pools (straight,
  settled); at the perceive step a tally of at least ``movers.min_features`` starts a WAIT
  instead of an action (:func:`should_yield`).
- WAIT: zero command. At rest the static world has no flow, so whatever flows is the mover;
  a frame with ``rest_min_features`` approaching features in the path regions shows it still
  coming and restarts the clear time; ``clear_s`` without one ends the wait (the object has
  crossed the line of sight and moves away from it, or has left the path regions). A sense
  phase that sees it coming again waits again.

Pure: :class:`YieldState` is frozen and passed in and returned; the clock is the stamp passed
in; the controller senses, this machine only decides.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import Enum
from typing import TYPE_CHECKING, Final, NamedTuple, Protocol, runtime_checkable

from taunav.errors import InputError

if TYPE_CHECKING:
    from taunav.config.control import MoversConfig

__all__ = [
    "PATH_REGIONS",
    "ApproachSample",
    "YieldOutcome",
    "YieldPhase",
    "YieldState",
    "path_approaching",
    "should_yield",
    "start_yield",
    "step_yield",
]

#: Regions whose approaching features count: the ones in front of the robot (the reference
#: layout's inner pair and centre; the eight-column layout's four middle columns). The far
#: regions see the walls beside the robot and objects well off its path.
PATH_REGIONS: Final = frozenset({"left", "centre", "right", "centre_left", "centre_right"})

#: Stamps are floats (k / 30 is not exact): a time is up this close to its bound (as in spa).
_TIME_EPS_S: Final = 1.0e-6


@runtime_checkable
class ApproachSample(Protocol):
    """A pooled sample that carries the cue: region names and approaching counts per region."""

    @property
    def names(self) -> tuple[str, ...]:
        """Region names, layout order."""

    @property
    def approaching(self) -> tuple[int, ...]:
        """Approaching features per region (layout order); empty = not measured."""


class YieldPhase(Enum):
    """State of the yield machine."""

    IDLE = "idle"
    WAIT = "wait"


class YieldOutcome(Enum):
    """What one step of a wait decided."""

    WAIT = "wait"  # keep standing
    RESUME = "resume"  # the object has gone by: a fresh sense phase
    GIVE_UP = "give_up"  # waited max_wait_s: the normal cycle, the cue ignored for a while


@dataclass(frozen=True)
class YieldState:
    """Memory of the yield machine.

    Attributes:
        phase: IDLE or WAIT.
        since_s: Stamp the wait started (NaN when IDLE).
        clear_since_s: Stamp of the first frame of the current run without the cue (NaN while
            the object is still coming).
        ignore_until_s: The cue is ignored before this stamp (after a wait that ran out).
        waits: Waits started since the controller's reset, >= 0.
    """

    phase: YieldPhase = YieldPhase.IDLE
    since_s: float = math.nan
    clear_since_s: float = math.nan
    ignore_until_s: float = -math.inf
    waits: int = 0

    def __post_init__(self) -> None:
        given: object = self.phase
        if not isinstance(given, YieldPhase):
            msg = f"YieldState.phase: expected a YieldPhase, got {given!r}"
            raise InputError(msg)

    @property
    def active(self) -> bool:
        """Whether the robot is waiting."""
        return self.phase is YieldPhase.WAIT


class YieldDecision(NamedTuple):
    """One step of a wait: the new state and what it decided."""

    state: YieldState
    outcome: YieldOutcome


def path_approaching(sample: object) -> int | None:
    """Approaching features of a sample in the path regions; None when it carries no cue."""
    if not isinstance(sample, ApproachSample) or not sample.approaching:
        return None
    return sum(
        n for name, n in zip(sample.names, sample.approaching, strict=True) if name in PATH_REGIONS
    )


def should_yield(state: YieldState, *, stamp_s: float, tally: int, config: MoversConfig) -> bool:
    """Whether a sense phase whose pooled frames showed ``tally`` approaching features waits."""
    return (
        config.enabled
        and state.phase is YieldPhase.IDLE
        and stamp_s >= state.ignore_until_s
        and tally >= config.min_features
    )


def start_yield(state: YieldState, *, stamp_s: float) -> YieldState:
    """Start waiting at ``stamp_s`` (the object is coming: not clear yet)."""
    return replace(
        state,
        phase=YieldPhase.WAIT,
        since_s=stamp_s,
        clear_since_s=math.nan,
        waits=state.waits + 1,
    )


def step_yield(
    state: YieldState, *, stamp_s: float, approaching: int | None, config: MoversConfig
) -> YieldDecision:
    """One frame of a wait.

    Args:
        state: A waiting state.
        stamp_s: Stamp of the frame, seconds.
        approaching: The frame's approaching features in the path regions; None = no flow
            this frame. At rest that is mostly a repeated frame (the flow stage gives none
            for a frame identical to the one before: nothing in view moved), so None counts
            as a frame without the cue.
        config: Thresholds and times.

    Returns:
        The new state and the outcome; IDLE after RESUME or GIVE_UP.
    """
    if stamp_s - state.since_s >= config.max_wait_s - _TIME_EPS_S:
        done = replace(
            state,
            phase=YieldPhase.IDLE,
            since_s=math.nan,
            clear_since_s=math.nan,
            ignore_until_s=stamp_s + config.cooldown_s,
        )
        return YieldDecision(done, YieldOutcome.GIVE_UP)
    if approaching is not None and approaching >= config.rest_min_features:
        return YieldDecision(replace(state, clear_since_s=math.nan), YieldOutcome.WAIT)
    clear_since_s = stamp_s if math.isnan(state.clear_since_s) else state.clear_since_s
    if stamp_s - clear_since_s >= config.clear_s - _TIME_EPS_S:
        done = replace(state, phase=YieldPhase.IDLE, since_s=math.nan, clear_since_s=math.nan)
        return YieldDecision(done, YieldOutcome.RESUME)
    return YieldDecision(replace(state, clear_since_s=clear_since_s), YieldOutcome.WAIT)
