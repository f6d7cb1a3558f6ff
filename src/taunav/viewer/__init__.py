"""Live viewer: stream a run or a replay to Rerun (``--viewer``, ``--viewer-out FILE.rrd``).

The closed-loop episode (:func:`taunav.experiments.episode.run_episode`) and the bag replay
(:func:`taunav.experiments.replay.replay_bag`) call an optional :class:`FrameObserver` once per
frame with an :class:`ObservedFrame`; :class:`RerunLogger` is the observer that logs to Rerun
(camera image, flow vectors, region rectangles and taus, mode, command, floor plan), and
:func:`open_rerun` spawns a viewer and/or records an ``.rrd`` file for it (docs/viewer.md).

rerun-sdk is optional (``pip install 'taunav[viewer]'``): :class:`FrameObserver`,
:class:`ObservedFrame`, :class:`ViewerError` and :func:`require_rerun` never import it; the
names of :mod:`taunav.viewer.rerun_log` import it on first use.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from taunav.viewer.observer import (
    INSTALL_HINT,
    MIN_RERUN,
    FrameObserver,
    ObservedFrame,
    ViewerError,
    require_rerun,
)

if TYPE_CHECKING:
    from taunav.viewer.rerun_log import (
        ENTITY_PATHS,
        RerunLogger,
        check_viewer_options,
        default_blueprint,
        open_rerun,
    )

__all__ = [
    "ENTITY_PATHS",
    "INSTALL_HINT",
    "MIN_RERUN",
    "FrameObserver",
    "ObservedFrame",
    "RerunLogger",
    "ViewerError",
    "check_viewer_options",
    "default_blueprint",
    "open_rerun",
    "require_rerun",
]

_NEED_RERUN = frozenset(
    {"ENTITY_PATHS", "RerunLogger", "check_viewer_options", "default_blueprint", "open_rerun"}
)


def __getattr__(name: str) -> object:
    """The names of :mod:`taunav.viewer.rerun_log`, imported (with rerun-sdk) on first use."""
    if name in _NEED_RERUN:
        return getattr(importlib.import_module("taunav.viewer.rerun_log"), name)
    msg = f"module {__name__!r} has no attribute {name!r}"
    raise AttributeError(msg)
