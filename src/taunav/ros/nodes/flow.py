"""The Optical Flow node's core (thesis 5.1): images in, OpticalFlow messages out."""

from __future__ import annotations

from typing import TYPE_CHECKING, Final

import cv2

from taunav.errors import TaunavError
from taunav.perception.flow import TrackerConfig
from taunav.pipeline import FlowStage
from taunav.ros.convert import flow_to_wire
from taunav.ros.nodes.common import (
    _check_type,
    _decode,
    _default_log,
    _Problem,
    _Problems,
    _resumed_after_gap,
    _run_with,
    _Stamp,
    _stamp_problem,
    _StampGuard,
)
from taunav.ros.params import NodeOptions

if TYPE_CHECKING:
    from taunav.config import RunConfig
    from taunav.ros.convert import CompressedImageData, ImageData, OpticalFlowData
    from taunav.ros.nodes.common import LogFn

__all__ = ["OpticalFlowCore"]


class OpticalFlowCore:
    """The Optical Flow node (thesis 5.1): images in, OpticalFlow messages out.

    The pipeline's :class:`~taunav.pipeline.FlowStage` behind stamp checks and decoding.

    Args:
        config: Feature tracker options; None = defaults (parameters ``perception.*``).
        log: Where problems are reported, one line each (default: the ``taunav.ros`` logger).

    Raises:
        ConfigError: If ``config`` is not a TrackerConfig.
    """

    node_name: Final = "optical_flow"

    def __init__(self, *, config: TrackerConfig | None = None, log: LogFn = _default_log) -> None:
        tracker_config = TrackerConfig() if config is None else config
        _check_type("OpticalFlowCore config", tracker_config, TrackerConfig)
        self._log = log
        self._problems = _Problems(log)
        self._run = _run_with(perception=tracker_config)
        self._options = NodeOptions()
        self._flow = FlowStage(tracker_config)
        self._guard = _StampGuard()
        self._size: tuple[int, ...] | None = None

    @property
    def config(self) -> TrackerConfig:
        """The tracker options in use."""
        return self._run.perception

    @property
    def run_config(self) -> RunConfig:
        """The configuration the node's parameters address."""
        return self._run

    @property
    def options(self) -> NodeOptions:
        """The node options."""
        return self._options

    def reconfigure(self, run_config: RunConfig, options: NodeOptions) -> None:
        """Use new parameters (see :func:`taunav.ros.params.apply_parameters`); tracks restart."""
        flow = FlowStage(run_config.perception)
        self._run, self._options, self._flow = run_config, options, flow
        self._size = None

    def reset(self) -> None:
        """Forget the previous frame and the stamps: the next image starts over."""
        self._flow.reset()
        self._guard.reset()
        self._size = None

    def on_image(self, msg: ImageData | CompressedImageData) -> OpticalFlowData | None:
        """Track features into this frame.

        Returns:
            The flow from the previous frame to this one (points in this frame, stamp and frame
            of ``msg``), or None: the first frame, after a restart or a size change, and for a
            frame that cannot be used (logged).
        """
        try:
            frame = _decode(msg)
        except (TaunavError, cv2.error) as exc:
            self._problems.report(_Problem.IMAGE, f"optical_flow: image dropped: {exc}")
            return None
        verdict = self._guard.check(msg.stamp_s, clock_reset_s=self._run.safety.clock_reset_s)
        if verdict in (_Stamp.INVALID, _Stamp.STALE):
            _stamp_problem(self._problems, "optical_flow image", verdict, msg.stamp_s,
                           self._guard.last_s)  # fmt: skip
            return None
        if verdict is _Stamp.RESTART:
            text = f"optical_flow: the clock jumped back to {msg.stamp_s:.3f} s: tracks reset"
            self._problems.report(_Problem.RESTART, text)
            self._flow.reset()
        elif _resumed_after_gap(self._problems, "optical_flow", self._guard, msg.stamp_s,
                                self._run.safety.lost_timeout_s):  # fmt: skip
            self._flow.reset()
        if self._size is not None and frame.shape != self._size:
            self._problems.report(
                _Problem.SIZE,
                f"optical_flow: image size changed from {self._size[1]}x{self._size[0]} to "
                f"{frame.shape[1]}x{frame.shape[0]}: tracks reset",
            )
            self._flow.reset()
        self._size = frame.shape
        self._guard.accept(msg.stamp_s)
        try:
            field = self._flow.update(frame, msg.stamp_s)
        except (TaunavError, cv2.error) as exc:
            self._problems.report(_Problem.IMAGE, f"optical_flow: image dropped: {exc}")
            self._flow.reset()
            return None
        self._problems.recovered()
        return None if field is None else flow_to_wire(field, frame_id=msg.frame_id)
