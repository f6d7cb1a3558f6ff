"""What the Sense-Perceive-Act controller takes and gives (thesis 3.2, Algorithm 1).

In: a :class:`PooledSample` per frame (a flow field, or the per-frame samples of a TauValues
message), pooled by a :class:`TauPool`. Out: a :class:`ControlOutput` per step, whose
:class:`Phase` is the ``phase`` column of trajectory.csv. The controller itself is
:class:`taunav.control.spa.SpaController`; these types live apart so that the shells that
only read its outputs (pipeline, ROS nodes, viewer) need not know its state machine.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Any, Protocol

from taunav.control.obstacle import ObstaclePhase
from taunav.control.recovery import RecoveryPhase
from taunav.control.scene import Scene
from taunav.types import Command, RoiTaus

__all__ = ["ControlOutput", "Phase", "PooledSample", "TauPool"]


class PooledSample(Protocol):
    """What the controller pools: a measurement over the interval ``(stamp - dt_s, stamp]``.

    A :class:`~taunav.types.FlowField` (one frame pair) or the
    :class:`~taunav.perception.FrameSamples` of one (e.g. from a TauValues message).
    """

    @property
    def dt_s(self) -> float:
        """Length of the measured interval, seconds, > 0."""

    @property
    def n_seen(self) -> int:
        """Features the camera saw in this frame (with a tau or not), >= 0."""


class TauPool(Protocol):
    """What the controller needs of a tau accumulator.

    ``taunav.perception.TauAccumulator`` pools FlowFields or their FrameSamples (per-feature
    taus, one trimmed mean per region at the end): the one pooling rule of
    :mod:`taunav.pipeline.stages`.
    """

    def add(self, field: Any) -> None:  # Any: each pool takes its own sample type
        """Pool one sample (the one given to :meth:`~taunav.control.spa.SpaController.step`)."""

    def result(self) -> RoiTaus:
        """Region taus over everything pooled since the last reset, seconds, NaN = missing."""

    def reset(self) -> None:
        """Forget everything pooled."""

    @property
    def n_frames(self) -> int:
        """Samples pooled since the last reset."""


class Phase(Enum):
    """Phase of the cycle; ``.value`` is the ``phase`` column of trajectory.csv."""

    SENSE = "sense"
    ACT = "act"
    CONTINUOUS = "continuous"


@dataclass(frozen=True)
class ControlOutput:
    """What the controller decided at one step.

    Attributes:
        command: Velocity command for the robot (finite, saturated).
        phase: SENSE, ACT or CONTINUOUS.
        mode: The scene the controller acts on (OBSTACLE during the whole manoeuvre).
        roi_taus: The region taus perceived at this step; None when the step did not perceive.
        perceived: Whether this step ran the perceive step (classify and choose an action).
        stopped: Whether the command is a safety stop (lost too long, unresolved obstacle,
            a surface across the path, waiting in the recovery, blocked).
        obstacle_phase: State of the obstacle manoeuvre.
        recovery: State of the recovery from a stop (IDLE in the normal cycle).
        blocked: The controller has declared the way blocked: zero speed from here on.
    """

    command: Command
    phase: Phase
    mode: Scene
    roi_taus: RoiTaus | None = None
    perceived: bool = False
    stopped: bool = False
    obstacle_phase: ObstaclePhase = ObstaclePhase.IDLE
    recovery: RecoveryPhase = RecoveryPhase.IDLE
    blocked: bool = False
