"""What a run or a replay tells an observer about each frame; the rerun-sdk check (no Rerun here).

:func:`taunav.experiments.episode.run_episode` and :func:`taunav.experiments.replay.replay_bag`
take an optional ``observer`` (a :class:`FrameObserver`): they call its ``start`` once, before
the first frame, then its ``frame`` once per frame with an :class:`ObservedFrame`. An observer
only looks: it gets read-only views of what the loop computed anyway and cannot change the run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Final, Protocol

import numpy as np
import numpy.typing as npt

from taunav.control.spa import ControlOutput
from taunav.errors import TaunavError
from taunav.sim.world import Pose2D
from taunav.types import Command, FlowField

if TYPE_CHECKING:
    from taunav.perception.roi import RoiLayout
    from taunav.sim.world import World

__all__ = [
    "INSTALL_HINT",
    "MIN_RERUN",
    "FrameObserver",
    "ObservedFrame",
    "ViewerError",
    "require_rerun",
]

#: What to install for the viewer.
INSTALL_HINT: Final = "pip install 'taunav[viewer]'"
#: Oldest rerun-sdk (major, minor) the viewer runs on: it uses StateChange, the state timeline
#: view and ``Viewer.spawn(extra_args=...)`` (tested with 0.46.1).
MIN_RERUN: Final = (0, 46)


class ViewerError(TaunavError):
    """The viewer cannot be used: rerun-sdk missing, no display, a bad ``.rrd`` path."""


def require_rerun(flag: str = "--viewer") -> None:
    """Import rerun-sdk (and its blueprint module) or say in one line how to install it.

    Call this before importing :mod:`taunav.viewer.rerun_log`, which needs it.

    Args:
        flag: The option that asked for the viewer, for the message.

    Raises:
        ViewerError: ``"<flag> needs rerun-sdk: pip install 'taunav[viewer]'"``, or, for a
            rerun-sdk older than :data:`MIN_RERUN` (the APIs the viewer uses), which version
            to upgrade to.
    """
    try:
        import rerun  # noqa: PLC0415  # optional and heavy: only when asked for
        import rerun.blueprint  # noqa: PLC0415
    except ImportError:
        msg = f"{flag} needs rerun-sdk: {INSTALL_HINT}"
        raise ViewerError(msg) from None
    version = str(getattr(rerun, "__version__", "0"))
    found = tuple(int(part) if part.isdigit() else 0 for part in version.split(".")[:2])
    if found < MIN_RERUN:
        wanted = ".".join(map(str, MIN_RERUN))
        msg = (
            f"{flag} needs rerun-sdk >= {wanted}, found {version}: "
            f"pip install -U 'rerun-sdk>={wanted}'"
        )
        raise ViewerError(msg)


@dataclass(frozen=True)
class ObservedFrame:
    """One frame of a run or a replay, as the loop saw it.

    Attributes:
        index: Frame number: 0 for the reset frame of a run and one more per step (the rows of
            trajectory.csv, ``frames`` in metrics.json); in a replay the ``frame`` column of
            taus.csv (the bag's frame, counting the frames the node ignored).
        stamp_s: The frame's stamp, seconds (simulated time, or the bag's clock).
        image: The camera frame, uint8 (H, W) (or (H, W, 3) BGR); None when the simulator did
            not render this frame (an act-phase frame skipped by ``sim.skip_unused_frames``).
        flow: The flow into this frame, None when the frame was not tracked or had no flow.
        step: The controller's answer to the frame: ``mode``, ``phase`` and, at a perceive
            step, the pooled region taus ``roi_taus`` (None at the other steps).
        command: The command sent for this frame: ``step.command`` in a run; in a replay the
            node's command, a stop while its perception is lost.
        pose: The robot's pose when the frame was taken (simulator only; None in a replay).
        yaw_rate_radps: The yaw rate reading given to the pipeline with the frame (the
            simulator's gyro over the frame period); None when there was none.
    """

    index: int
    stamp_s: float
    image: npt.NDArray[np.uint8] | None
    flow: FlowField | None
    step: ControlOutput
    command: Command
    pose: Pose2D | None = None
    yaw_rate_radps: float | None = None


class FrameObserver(Protocol):
    """Something that watches a run or a replay frame by frame (e.g. the Rerun viewer)."""

    def start(self, *, layout: RoiLayout, world: World | None) -> None:
        """Called once before the first frame.

        Args:
            layout: The regions of interest the taus are measured in.
            world: The simulated world (walls, boxes, pillars, goal); None in a replay.
        """

    def frame(self, frame: ObservedFrame) -> None:
        """Called once per frame, after the controller answered it."""
