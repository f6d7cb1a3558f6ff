"""Middleware-neutral cores of the ROS nodes (thesis 4.2), and a combined node.

The three nodes of the thesis (Optical Flow, Tau Computation, Controller) and a combined node
(image in, command out, in one process).

Each core is a plain class: a message in (the dataclasses of :mod:`taunav.ros.convert`), the
messages out, on the clock of the message stamps plus an explicit ``now_s`` for timers. It holds
no logic beyond calling taunav. The ROS 1 and ROS 2 adapters only move fields between their
middleware and these cores.

Bad input never raises: an ``on_*`` method logs one line through ``log`` (the adapter passes its
logger's warn) and returns None (or, for the controller, the command in force, or a stop). A
burst of the same problem (a camera with a wrong encoding at 30 Hz, a replayed stretch of old
stamps) is logged once, with a count when it ends. Stamps must increase: a repeated or earlier
stamp is ignored; a jump back by ``safety.clock_reset_s`` or more is a clock restart (a bag
looping, a simulator reset) and the core starts over.

Threads: a core is not thread-safe. Call it from one thread at a time: rclpy's default
single-threaded executor does; rospy runs every subscriber and timer in a thread of its own, so
its adapter holds a lock around each call.

Safety: the controller and the combined node command zero speed while they have no valid
perception. Perception is valid while its stream flows: the controller receives TauValues with
usable stamps, the combined node makes flow fields from its frames. Before the first one the
command is zero; when ``on_tick`` is called from a timer, it is zero again once none has arrived
for ``safety.lost_timeout_s`` (measured on the tick clock, so an offset between the camera's and
the node's clocks does not matter), and when perception returns the cycle restarts with a fresh
sense phase. What the stream says is the controller's business: regions without a tau make the
scene ``lost``, and :class:`~taunav.control.spa.SpaController` stops the robot once perception
has been lost for ``safety.lost_timeout_s``. (A stricter rule, "no region tau = no perception",
would never start: a robot at rest sees no flow.)
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, replace
from enum import Enum
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Final, TypeAlias

import cv2

from taunav.config import RobotConfig, RunConfig
from taunav.config.control import ControllerConfig
from taunav.control.spa import ControlOutput, Phase
from taunav.errors import ConfigError, InputError, TaunavError
from taunav.perception.draw import annotate_frame
from taunav.perception.flow import TrackerConfig
from taunav.perception.intrinsics import CameraIntrinsics, intrinsics_from_camera_info
from taunav.perception.roi import LayoutPreset, RoiLayout, TauFilterConfig
from taunav.perception.tau import check_principal_point
from taunav.pipeline import (
    ControlStage,
    FlowStage,
    Pipeline,
    TauStage,
    TauStageOutput,
)
from taunav.ros.convert import (
    CompressedImageData,
    ImageData,
    OpticalFlowData,
    TauValuesData,
    TwistData,
    array_to_image,
    command_to_twist,
    compressed_to_array,
    flow_from_wire,
    flow_to_wire,
    image_to_array,
    samples_from_wire,
    taus_to_wire,
)
from taunav.ros.params import NodeOptions

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    import numpy as np
    import numpy.typing as npt

    from taunav.control.scene import Scene

    #: What the cores log problems through (an adapter's logger's warn).
    LogFn: TypeAlias = Callable[[str], None]

    from taunav.perception.accumulate import FrameSamples
    from taunav.types import FlowField, RoiTaus

__all__ = [
    "TOPICS",
    "CombinedCore",
    "CombinedOutput",
    "ControllerCore",
    "OpticalFlowCore",
    "TauCore",
]

#: Default topics (DESIGN.md section 6; remappable in both adapters).
TOPICS: Final = MappingProxyType(
    {
        "image": "/front/image_raw",
        "camera_info": "/front/camera_info",
        "flow": "/optical_flow",
        "taus": "/tau_values",
        "cmd_vel": "/jackal_velocity_controller/cmd_vel",
        "debug_image": "/taunav/debug_image",
    }
)


def _default_log(text: str) -> None:
    logging.getLogger("taunav.ros").warning("%s", text)


class _Problems:
    """Logs the first message of a burst of one kind of problem, and a count when it ends."""

    def __init__(self, log: LogFn) -> None:
        self._log = log
        self._active: dict[str, int] = {}

    def report(self, kind: str, text: str) -> None:
        if kind in self._active:
            self._active[kind] += 1
            return
        self._active[kind] = 0
        self._log(f"{text} (further {kind} problems are counted until the stream recovers)")

    def recovered(self) -> None:
        for kind, more in self._active.items():
            if more:
                self._log(f"{kind}: {more} more message(s) were ignored before recovery")
        self._active.clear()


class _Stamp(Enum):
    """Verdict on a message stamp."""

    NEXT = "next"  # after the previous one: use it
    INVALID = "invalid"  # not finite: ignore
    STALE = "stale"  # repeated or slightly earlier: ignore
    RESTART = "restart"  # far earlier: the clock restarted; start over


class _StampGuard:
    """Keeps message stamps increasing (module docstring)."""

    def __init__(self) -> None:
        self.last_s: float | None = None

    def check(self, stamp_s: float, *, clock_reset_s: float) -> _Stamp:
        if not math.isfinite(stamp_s):
            return _Stamp.INVALID
        if self.last_s is None or stamp_s > self.last_s:
            return _Stamp.NEXT
        if stamp_s <= self.last_s - clock_reset_s:
            return _Stamp.RESTART
        return _Stamp.STALE

    def accept(self, stamp_s: float) -> None:
        self.last_s = stamp_s

    def reset(self) -> None:
        self.last_s = None


def _stamp_problem(problems: _Problems, what: str, verdict: _Stamp, stamp_s: float,
                   last_s: float | None) -> None:  # fmt: skip
    if verdict is _Stamp.INVALID:
        problems.report("stamp", f"{what}: stamp {stamp_s} s is not a finite time: ignored")
    else:
        problems.report(
            "stamp",
            f"{what}: stamp {stamp_s:.6f} s is not after the previous {last_s:.6f} s "
            "(out of order or repeated): ignored",
        )


def _decode(msg: ImageData | CompressedImageData) -> npt.NDArray[np.uint8]:
    given: object = msg  # object: adapters may pass anything
    if isinstance(given, ImageData):
        return image_to_array(given)
    if isinstance(given, CompressedImageData):
        return compressed_to_array(given)
    text = f"expected an ImageData or CompressedImageData, got {type(given).__name__}"
    raise InputError(text)


def _run_with(**sections: Any) -> RunConfig:  # RunConfig sections by name
    try:
        return replace(RunConfig(), **sections)
    except (TypeError, ValueError) as exc:
        raise ConfigError(str(exc)) from None


def _check_type(name: str, value: object, kind: type) -> None:
    if not isinstance(value, kind):
        msg = f"{name}: expected a {kind.__name__}, got {type(value).__name__}"
        raise ConfigError(msg)


class _Intrinsics:
    """The principal point source of a tau-computing core: CameraInfo / YAML intrinsics."""

    def __init__(self, log: LogFn) -> None:
        self._log = log
        self.camera: CameraIntrinsics | None = None
        self._scaled_for: tuple[int, int] | None = None

    def set(self, intrinsics: CameraIntrinsics) -> None:
        given: object = intrinsics
        if not isinstance(given, CameraIntrinsics):
            msg = f"set_intrinsics: expected CameraIntrinsics, got {type(given).__name__}"
            raise InputError(msg)
        if intrinsics == self.camera:
            return  # CameraInfo repeats with every frame
        self.camera = intrinsics
        self._scaled_for = None
        self._log(
            f"camera intrinsics {intrinsics.width}x{intrinsics.height}: principal point "
            f"({intrinsics.cx:.2f}, {intrinsics.cy:.2f}) px replaces the image-centre default"
        )

    def principal_point(self, width: int, height: int) -> tuple[float, float] | None:
        camera = self.camera
        if camera is None:
            return None
        if (width, height) != (camera.width, camera.height) and self._scaled_for != (width, height):
            self._scaled_for = (width, height)
            cx, cy = camera.principal_point_px(width=width, height=height)
            self._log(
                f"images are {width}x{height} but the intrinsics are for "
                f"{camera.width}x{camera.height}: principal point scaled to ({cx:.2f}, {cy:.2f}) px"
            )
        return camera.principal_point_px(width=width, height=height)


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
            self._problems.report("image", f"optical_flow: image dropped: {exc}")
            return None
        verdict = self._guard.check(msg.stamp_s, clock_reset_s=self._run.safety.clock_reset_s)
        if verdict in (_Stamp.INVALID, _Stamp.STALE):
            _stamp_problem(self._problems, "optical_flow image", verdict, msg.stamp_s,
                           self._guard.last_s)  # fmt: skip
            return None
        if verdict is _Stamp.RESTART:
            self._log(f"optical_flow: the clock jumped back to {msg.stamp_s:.3f} s: tracks reset")
            self._flow.reset()
        if self._size is not None and frame.shape != self._size:
            self._log(
                f"optical_flow: image size changed from {self._size[1]}x{self._size[0]} to "
                f"{frame.shape[1]}x{frame.shape[0]}: tracks reset"
            )
            self._flow.reset()
        self._size = frame.shape
        self._guard.accept(msg.stamp_s)
        try:
            field = self._flow.update(frame, msg.stamp_s)
        except (TaunavError, cv2.error) as exc:
            self._problems.report("image", f"optical_flow: image dropped: {exc}")
            self._flow.reset()
            return None
        self._problems.recovered()
        return None if field is None else flow_to_wire(field, frame_id=msg.frame_id)


class TauCore:
    """The Tau Computation node (thesis 5.2): OpticalFlow in, TauValues (per frame) out.

    The pipeline's :class:`~taunav.pipeline.TauStage`: each TauValues holds the thesis's
    per-frame region taus and the frame's per-feature samples, which the Controller pools.

    Args:
        layout: Regions; None = the reference rectangles (parameter ``layout``, a preset).
        config: Trim and minimum count (parameters ``tau.*``); None = defaults.
        principal_point_px: (cx, cy) origin of tau in pixels; None = the image centre
            ``((W - 1) / 2, (H - 1) / 2)``. Intrinsics (:meth:`set_intrinsics`) replace it.
        undistort: Undistort feature positions with the intrinsics' distortion before tau
            (parameter ``node.undistort``).
        log: Where problems are reported.

    Raises:
        ConfigError: For a wrong layout or config type.
        InputError: If ``principal_point_px`` is not two finite numbers.
    """

    node_name: Final = "tau_computation"

    def __init__(
        self,
        *,
        layout: RoiLayout | None = None,
        config: TauFilterConfig | None = None,
        principal_point_px: tuple[float, float] | None = None,
        undistort: bool = False,
        log: LogFn = _default_log,
    ) -> None:
        tau_config = TauFilterConfig() if config is None else config
        _check_type("TauCore config", tau_config, TauFilterConfig)
        chosen = RoiLayout.reference() if layout is None else layout
        _check_type("TauCore layout", chosen, RoiLayout)
        preset = _preset_of(chosen)
        self._custom_layout = None if preset is not None else chosen
        self._run = _run_with(tau=tau_config, layout=preset or LayoutPreset.REFERENCE)
        self._options = NodeOptions(undistort=undistort)
        self._fixed_point = (
            None
            if principal_point_px is None
            else check_principal_point(principal_point_px, width_px=1, height_px=1)
        )
        self._stage = self._make_stage(chosen)
        self._log = log
        self._problems = _Problems(log)
        self._intrinsics = _Intrinsics(log)
        self._guard = _StampGuard()

    def _make_stage(self, layout: RoiLayout) -> TauStage:
        return TauStage(
            layout=layout,
            config=self._run.tau,
            principal_point_px=self._fixed_point,
            undistort=self._options.undistort,
        )

    @property
    def layout(self) -> RoiLayout:
        """The regions in use."""
        return self._stage.layout

    @property
    def config(self) -> TauFilterConfig:
        """The filtering options in use."""
        return self._run.tau

    @property
    def intrinsics(self) -> CameraIntrinsics | None:
        """The camera intrinsics, once known."""
        return self._intrinsics.camera

    @property
    def run_config(self) -> RunConfig:
        """The configuration the node's parameters address."""
        return self._run

    @property
    def options(self) -> NodeOptions:
        """The node options."""
        return self._options

    def reconfigure(self, run_config: RunConfig, options: NodeOptions) -> None:
        """Use new parameters; a new ``layout`` preset replaces a custom layout."""
        layout = self._stage.layout
        if run_config.layout is not self._run.layout or self._custom_layout is None:
            layout = RoiLayout.preset(run_config.layout)
            self._custom_layout = None
        self._run, self._options = run_config, options
        self._stage = self._make_stage(layout)
        self._stage.set_intrinsics(self._intrinsics.camera)

    def set_intrinsics(self, intrinsics: CameraIntrinsics) -> None:
        """Measure tau from the calibrated principal point (scaled if the images differ in size).

        Raises:
            InputError: If ``intrinsics`` is not a CameraIntrinsics.
        """
        self._intrinsics.set(intrinsics)
        self._stage.set_intrinsics(self._intrinsics.camera)

    def on_camera_info(
        self, *, height: int, width: int, k: Sequence[float], d: Sequence[float]
    ) -> bool:
        """Take the intrinsics of a sensor_msgs/CameraInfo; logs and returns False if unusable."""
        try:
            self.set_intrinsics(intrinsics_from_camera_info(height, width, k, d))
        except InputError as exc:
            self._problems.report("camera_info", f"tau_computation: CameraInfo ignored: {exc}")
            return False
        return True

    def principal_point_px(self, *, width: int, height: int) -> tuple[float, float]:
        """The (cx, cy) tau is measured from for images of this size (TauStage's rule)."""
        self._intrinsics.principal_point(width, height)  # logs a size mismatch once
        return self._stage.principal_point_px(width=width, height=height)

    def on_flow(self, msg: OpticalFlowData) -> TauValuesData | None:
        """Region taus of one frame (thesis 5.2), or None for an unusable message (logged)."""
        try:
            field = flow_from_wire(msg)
        except TaunavError as exc:
            self._problems.report("flow", f"tau_computation: OpticalFlow dropped: {exc}")
            return None
        verdict = self._guard.check(field.stamp_s, clock_reset_s=self._run.safety.clock_reset_s)
        if verdict is _Stamp.STALE:
            _stamp_problem(self._problems, "tau_computation OpticalFlow", verdict, field.stamp_s,
                           self._guard.last_s)  # fmt: skip
            return None
        self._guard.accept(field.stamp_s)
        self.principal_point_px(width=field.width_px, height=field.height_px)
        out = self._stage.update(field)
        self._problems.recovered()
        return _taus_message(out, height=msg.height, width=msg.width, frame_id=msg.frame_id)


def _taus_message(out: TauStageOutput, *, height: int, width: int, frame_id: str) -> TauValuesData:
    """The TauValues of one frame: per-frame region taus and the per-feature samples."""
    return taus_to_wire(
        out.frame_taus.to_roi_taus(),
        height=height,
        width=width,
        frame_id=frame_id,
        samples=out.samples,
    )


def _preset_of(layout: RoiLayout) -> LayoutPreset | None:
    for preset in LayoutPreset:
        if RoiLayout.preset(preset) == layout:
            return preset
    return None


class _Watchdog:
    """Zero speed while there is no valid perception (module docstring, Safety)."""

    def __init__(self, log: LogFn, what: str) -> None:
        self._log = log
        self._what = what
        self.perceiving = False  # a valid perception arrived and has not timed out
        self._restart = False  # the next valid perception restarts the cycle
        self._seen_since_tick = False
        self._last_valid_tick_s: float | None = None

    def valid(self) -> bool:
        """Note a valid perception; True when the cycle must restart (after a timeout)."""
        restart = self._restart
        if restart:
            self._log(f"{self._what}: valid perception again: driving")
        self.perceiving = True
        self._restart = False
        self._seen_since_tick = True
        return restart

    def tick(self, now_s: float, *, timeout_s: float) -> bool:
        """Advance the timer clock; True when the command must be zero now."""
        last = self._last_valid_tick_s
        if self._seen_since_tick or last is None or now_s < last:
            self._last_valid_tick_s = last = now_s
            self._seen_since_tick = False
        if self.perceiving and now_s - last >= timeout_s:
            self._log(
                f"{self._what}: no valid perception for {now_s - last:.2f} s "
                f"(safety.lost_timeout_s = {timeout_s:g} s): stopping"
            )
            self.perceiving = False
            self._restart = True
        return not self.perceiving


class ControllerCore:
    """The Controller node: TauValues (per frame) in, Twist out, Sense-Perceive-Act cycle.

    The pipeline's :class:`~taunav.pipeline.ControlStage`: the per-feature samples of the
    TauValues of a sense phase are pooled per region, one trimmed mean each at its end (the
    pooling rule of :mod:`taunav.pipeline.stages`, the same as in ``taunav run`` and the
    combined node), and the cycle of Algorithm 1 runs on the message stamps. The layout
    (parameter ``layout``) must be the Tau Computation node's: a message whose regions differ
    is dropped (logged).

    Args:
        config: Controller configuration (parameters ``spa.*``, ``laws.*``, ``scene.*``,
            ``safety.*``, ``obstacle.*``); None = defaults.
        speed_mps: Cruising speed, m/s (parameter ``robot.speed_mps``).
        layout: Regions of the samples it receives (parameter ``layout``).
        tau: Trim and minimum count of the pool (parameters ``tau.*``); None = defaults.
        log: Where problems are reported.

    Raises:
        ConfigError: For a wrong config, or a speed outside [0, 2] m/s.
    """

    node_name: Final = "controller"

    def __init__(
        self,
        *,
        config: ControllerConfig | None = None,
        speed_mps: float = 0.5,
        layout: LayoutPreset = LayoutPreset.REFERENCE,
        tau: TauFilterConfig | None = None,
        log: LogFn = _default_log,
    ) -> None:
        control = ControllerConfig() if config is None else config
        _check_type("ControllerCore config", control, ControllerConfig)
        tau_config = TauFilterConfig() if tau is None else tau
        _check_type("ControllerCore tau", tau_config, TauFilterConfig)
        _check_type("ControllerCore layout", layout, LayoutPreset)
        self._run = _run_with(
            robot=replace(RobotConfig(), speed_mps=speed_mps), spa=control.spa, laws=control.laws,
            scene=control.scene, safety=control.safety, obstacle=control.obstacle,
            tau=tau_config, layout=layout,
        )  # fmt: skip
        self._options = NodeOptions()
        self._stage = self._make_stage(self._run)
        self._log = log
        self._problems = _Problems(log)
        self._guard = _StampGuard()
        self._watchdog = _Watchdog(log, "controller")
        self._output: ControlOutput | None = None
        self._twist = TwistData.stop()

    @staticmethod
    def _make_stage(run: RunConfig) -> ControlStage:
        return ControlStage(
            layout=RoiLayout.preset(run.layout), tau=run.tau, controller=run.controller(),
            speed_mps=run.robot.speed_mps,
        )  # fmt: skip

    @property
    def config(self) -> ControllerConfig:
        """The controller configuration in use."""
        return self._stage.controller.config

    @property
    def speed_mps(self) -> float:
        """The cruising speed, m/s."""
        return self._stage.controller.speed_mps

    @property
    def run_config(self) -> RunConfig:
        """The configuration the node's parameters address."""
        return self._run

    @property
    def options(self) -> NodeOptions:
        """The node options."""
        return self._options

    @property
    def mode(self) -> Scene:
        """The scene acted on (``.value``: the mode name of trajectory.csv)."""
        return self._stage.controller.mode

    @property
    def phase(self) -> Phase:
        """The phase of the cycle at the last message."""
        if self._output is not None:
            return self._output.phase
        return Phase.SENSE if self._run.spa.enabled else Phase.CONTINUOUS

    @property
    def last_output(self) -> ControlOutput | None:
        """What the controller decided at the last accepted message."""
        return self._output

    def reconfigure(self, run_config: RunConfig, options: NodeOptions) -> None:
        """Use new parameters; the cycle restarts with a fresh sense phase."""
        self._stage = self._make_stage(run_config)
        self._run, self._options = run_config, options
        self._guard.reset()

    def reset(self) -> None:
        """Start over: a fresh sense phase at the next message."""
        self._stage.reset()
        self._guard.reset()
        self._output = None

    def on_taus(self, msg: TauValuesData) -> TwistData:
        """Advance the cycle with one frame's region taus.

        Returns:
            The command until the next message: zero while there is no valid perception; the
            command in force for an ignored message (out of order, repeated, not finite).
        """
        verdict = self._guard.check(msg.stamp_s, clock_reset_s=self._run.safety.clock_reset_s)
        if verdict in (_Stamp.INVALID, _Stamp.STALE):
            _stamp_problem(self._problems, "controller TauValues", verdict, msg.stamp_s,
                           self._guard.last_s)  # fmt: skip
            return self._twist
        if verdict is _Stamp.RESTART:
            self._log(f"controller: the clock jumped back to {msg.stamp_s:.3f} s: cycle restarts")
            self._stage.reset()
        self._guard.accept(msg.stamp_s)
        samples = self._samples(msg)
        if self._watchdog.valid():
            self._stage.reset()
        self._output = self._stage.step(samples, msg.stamp_s)
        self._problems.recovered()
        perceiving = self._watchdog.perceiving
        self._twist = command_to_twist(self._output.command) if perceiving else TwistData.stop()
        return self._twist

    def _samples(self, msg: TauValuesData) -> FrameSamples | None:
        """The message's samples, or None (logged) when it has none usable for this layout."""
        try:
            samples = samples_from_wire(msg)
        except InputError as exc:
            self._problems.report("samples", f"controller: TauValues samples dropped: {exc}")
            return None
        names = self._stage.layout.names
        if samples is None:
            self._problems.report(
                "samples",
                "controller: TauValues without per-feature samples (regions, counts, samples): "
                "nothing to pool; is the publisher taunav's tau_computation?",
            )
        elif samples.names != names:
            self._problems.report(
                "samples",
                f"controller: TauValues of regions {list(samples.names)}, the layout parameter "
                f"gives {list(names)}: set the same layout on both nodes",
            )
            return None
        return samples

    def on_tick(self, now_s: float) -> TwistData | None:
        """Timer callback (e.g. 10 Hz) on the node's clock.

        Returns:
            A stop Twist while there is no valid perception (none yet, or none for
            ``safety.lost_timeout_s`` of this clock); else None (the last command stands).
        """
        return _tick(self, now_s)


def _tick(core: ControllerCore | CombinedCore, now_s: float) -> TwistData | None:
    try:
        now = float(now_s)
    except (TypeError, ValueError):
        now = math.nan
    if not math.isfinite(now):
        core._problems.report("clock", f"{core.node_name}: tick at {now_s!r} is not a finite time")
        return TwistData.stop() if not core._watchdog.perceiving else None
    if core._watchdog.tick(now, timeout_s=core.run_config.safety.lost_timeout_s):
        core._twist = TwistData.stop()
        return core._twist
    return None


@dataclass(frozen=True)
class CombinedOutput:
    """What the combined node makes of one image.

    Attributes:
        twist: The command until the next image (zero while there is no valid perception).
        flow: The frame's OpticalFlow message, or None (first frame, unusable image).
        taus: The frame's per-frame TauValues message, or None when there is no flow.
        mode: The scene acted on (``Scene.value``: corridor, turn_left, ..., lost).
        phase: ``sense``, ``act`` or ``continuous``.
        accepted: False when the image was ignored (undecodable, stamp out of order); the
            command is then the one in force.
    """

    twist: TwistData
    flow: OpticalFlowData | None
    taus: TauValuesData | None
    mode: str
    phase: str
    accepted: bool = True


class CombinedCore:
    """Image in, command out, in one process (the three nodes without the middleware between).

    The pipeline (:class:`taunav.pipeline.Pipeline`) that ``taunav run`` drives, behind stamp
    checks, decoding and the perception watchdog. Tau is measured from the camera's principal
    point: the intrinsics when known (:meth:`set_intrinsics`), else ``camera.principal_x_px`` /
    ``principal_y_px`` when set, else the image centre ``((W - 1) / 2, (H - 1) / 2)``.

    Args:
        run_config: Configuration; its ``perception``, ``tau``, ``layout``, controller sections
            and ``robot.speed_mps`` are used; None = defaults.
        undistort: Undistort feature positions with the intrinsics' distortion.
        log: Where problems are reported.

    Raises:
        ConfigError: For a wrong configuration.
    """

    node_name: Final = "combined"

    def __init__(
        self,
        *,
        run_config: RunConfig | None = None,
        undistort: bool = False,
        log: LogFn = _default_log,
    ) -> None:
        run = RunConfig() if run_config is None else run_config
        _check_type("CombinedCore run_config", run, RunConfig)
        self._log = log
        self._problems = _Problems(log)
        self._intrinsics = _Intrinsics(log)
        self._guard = _StampGuard()
        self._watchdog = _Watchdog(log, "combined")
        self._options = NodeOptions(undistort=undistort)
        self._run = run
        self._pipeline = Pipeline(run.pipeline(undistort=undistort))
        self._size: tuple[int, ...] | None = None
        self._twist = TwistData.stop()
        self._output: ControlOutput | None = None
        self._frame: npt.NDArray[np.uint8] | None = None
        self._frame_id = ""
        self._stamp_s = 0.0
        self._field: FlowField | None = None
        self._taus: RoiTaus | None = None

    @property
    def run_config(self) -> RunConfig:
        """The configuration in use."""
        return self._run

    @property
    def options(self) -> NodeOptions:
        """The node options."""
        return self._options

    @property
    def layout(self) -> RoiLayout:
        """The regions in use."""
        return self._pipeline.layout

    @property
    def intrinsics(self) -> CameraIntrinsics | None:
        """The camera intrinsics, once known."""
        return self._intrinsics.camera

    @property
    def mode(self) -> Scene:
        """The scene acted on."""
        return self._pipeline.control_stage.controller.mode

    @property
    def phase(self) -> Phase:
        """The phase of the cycle at the last image."""
        if self._output is not None:
            return self._output.phase
        return Phase.SENSE if self._run.spa.enabled else Phase.CONTINUOUS

    @property
    def last_output(self) -> ControlOutput | None:
        """What the controller decided at the last accepted image."""
        return self._output

    @property
    def last_taus(self) -> RoiTaus | None:
        """Per-frame region taus of the last accepted image (with counts), None without flow."""
        return self._taus

    def reconfigure(self, run_config: RunConfig, options: NodeOptions) -> None:
        """Use new parameters.

        Any change starts the pipeline over: new tracks and a fresh sense phase.
        """
        if run_config == self._run and options == self._options:
            return
        pipeline = Pipeline(run_config.pipeline(undistort=options.undistort))
        pipeline.tau_stage.set_intrinsics(self._intrinsics.camera)
        self._pipeline = pipeline
        self._size = None
        self._run, self._options = run_config, options

    def reset(self) -> None:
        """Start over: tracks, cycle and stamps."""
        self._pipeline.reset()
        self._guard.reset()
        self._size = None
        self._output = None

    def set_intrinsics(self, intrinsics: CameraIntrinsics) -> None:
        """Measure tau from the calibrated principal point (see :meth:`TauCore.set_intrinsics`).

        Raises:
            InputError: If ``intrinsics`` is not a CameraIntrinsics.
        """
        self._intrinsics.set(intrinsics)
        self._pipeline.tau_stage.set_intrinsics(self._intrinsics.camera)

    def on_camera_info(
        self, *, height: int, width: int, k: Sequence[float], d: Sequence[float]
    ) -> bool:
        """Take the intrinsics of a sensor_msgs/CameraInfo; logs and returns False if unusable."""
        try:
            self.set_intrinsics(intrinsics_from_camera_info(height, width, k, d))
        except InputError as exc:
            self._problems.report("camera_info", f"combined: CameraInfo ignored: {exc}")
            return False
        return True

    def principal_point_px(self, *, width: int, height: int) -> tuple[float, float]:
        """The (cx, cy) tau is measured from for images of this size (class docstring)."""
        self._intrinsics.principal_point(width, height)  # logs a size mismatch once
        return self._pipeline.tau_stage.principal_point_px(width=width, height=height)

    def _hold(self) -> CombinedOutput:
        return CombinedOutput(
            self._twist, None, None, self.mode.value, self.phase.value, accepted=False
        )

    def on_image(self, msg: ImageData | CompressedImageData) -> CombinedOutput:
        """Perceive and control on one frame.

        Returns:
            The command and the frame's flow and taus (None where there are none); for an
            unusable image (logged) the command in force and no flow.
        """
        try:
            frame = _decode(msg)
        except (TaunavError, cv2.error) as exc:
            self._problems.report("image", f"combined: image dropped: {exc}")
            return self._hold()
        verdict = self._guard.check(msg.stamp_s, clock_reset_s=self._run.safety.clock_reset_s)
        if verdict in (_Stamp.INVALID, _Stamp.STALE):
            _stamp_problem(self._problems, "combined image", verdict, msg.stamp_s,
                           self._guard.last_s)  # fmt: skip
            return self._hold()
        if verdict is _Stamp.RESTART:
            self._log(f"combined: the clock jumped back to {msg.stamp_s:.3f} s: starting over")
            self._pipeline.reset()
        if self._size is not None and frame.shape != self._size:
            self._log(
                f"combined: image size changed from {self._size[1]}x{self._size[0]} to "
                f"{frame.shape[1]}x{frame.shape[0]}: tracks reset"
            )
            self._pipeline.reset_tracks()
        self._size = frame.shape
        self._guard.accept(msg.stamp_s)
        height, width = frame.shape
        self.principal_point_px(width=width, height=height)
        try:
            _, out = self._pipeline.sense(frame, msg.stamp_s)
        except (TaunavError, cv2.error) as exc:
            self._problems.report("image", f"combined: image dropped: {exc}")
            self._pipeline.reset_tracks()
            return self._hold()
        if out is not None and self._watchdog.valid():
            self._pipeline.control_stage.reset()
        self._output = self._pipeline.act(out, msg.stamp_s)
        perceiving = self._watchdog.perceiving
        self._twist = command_to_twist(self._output.command) if perceiving else TwistData.stop()
        field = None if out is None else out.field
        taus = None if out is None else out.frame_taus.to_roi_taus()
        self._frame, self._frame_id, self._stamp_s = frame, msg.frame_id, msg.stamp_s
        self._field, self._taus = field, taus
        self._problems.recovered()
        return CombinedOutput(
            twist=self._twist,
            flow=None if field is None else flow_to_wire(field, frame_id=msg.frame_id),
            taus=None if out is None else _taus_message(
                out, height=height, width=width, frame_id=msg.frame_id
            ),
            mode=self._output.mode.value,
            phase=self._output.phase.value,
        )  # fmt: skip

    def on_tick(self, now_s: float) -> TwistData | None:
        """Timer callback; see :meth:`ControllerCore.on_tick`."""
        return _tick(self, now_s)

    def debug_image(self, frame: npt.NDArray[np.generic] | None = None) -> ImageData:
        """The last frame annotated (flow, per-feature tau, regions, region taus, mode) as bgr8.

        Args:
            frame: The image to draw on (e.g. the colour original of the last message); None =
                the last frame received, in gray.

        Raises:
            InputError: If no frame was received yet and none is given, or ``frame`` is not the
                size of the last one.
        """
        image = self._frame if frame is None else frame
        if image is None:
            msg = "debug_image: no frame received yet"
            raise InputError(msg)
        height, width = image.shape[:2]
        field = self._field
        if field is not None and (field.width_px, field.height_px) != (width, height):
            field = None
        point = self.principal_point_px(width=width, height=height)
        bgr = annotate_frame(image, field, self._taus, layout=self.layout, principal_point_px=point)
        _draw_status(bgr, f"{self.mode.value} {self.phase.value}  v {self._twist.linear_x:.2f} "
                          f"m/s  u {self._twist.angular_z:+.2f} rad/s")  # fmt: skip
        return array_to_image(bgr, stamp_s=self._stamp_s, frame_id=self._frame_id, encoding="bgr8")


def _draw_status(image: npt.NDArray[np.uint8], text: str) -> None:
    height, width = image.shape[:2]
    scale = max(0.35, width / 1500)
    thickness = max(1, round(width / 600))
    origin = (4, height - 6)
    # Outlined so it reads on any texture.
    cv2.putText(image, text, origin, cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), thickness + 2)
    cv2.putText(image, text, origin, cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), thickness)
