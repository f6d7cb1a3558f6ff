"""The Controller node's core: TauValues (per frame) in, Twist out, Sense-Perceive-Act cycle."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Final

from taunav.config import RobotConfig
from taunav.config.control import ControllerConfig
from taunav.control.spa import Phase
from taunav.errors import InputError
from taunav.perception.roi import LayoutPreset, RoiLayout, TauFilterConfig
from taunav.pipeline import ControlStage
from taunav.ros.convert import TwistData, command_to_twist, samples_from_wire
from taunav.ros.nodes.common import (
    _camera_info_intrinsics,
    _check_type,
    _default_log,
    _hfov_line,
    _Problem,
    _Problems,
    _rescaled,
    _run_with,
    _Stamp,
    _stamp_problem,
    _StampGuard,
    _tick,
    _Watchdog,
)
from taunav.ros.params import NodeOptions

if TYPE_CHECKING:
    from collections.abc import Sequence

    from taunav.config import RunConfig
    from taunav.control.scene import Scene
    from taunav.control.spa import ControlOutput
    from taunav.perception.accumulate import FrameSamples
    from taunav.ros.convert import TauValuesData
    from taunav.ros.nodes.common import LogFn

__all__ = ["ControllerCore"]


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
        self._camera_hfov_deg: float | None = None
        self._stage = self._make_stage(self._run, None)
        self._log = log
        self._problems = _Problems(log)
        self._guard = _StampGuard()
        self._watchdog = _Watchdog(log, "controller")
        self._output: ControlOutput | None = None
        self._twist = TwistData.stop()

    @staticmethod
    def _make_stage(run: RunConfig, hfov_deg: float | None) -> ControlStage:
        # The node takes no camera parameter and TauValues carries no focal length: the field
        # of view is CameraInfo's (on_camera_info), and until one arrives the gains act as
        # given (laws.reference_hfov_deg), not scaled for the run's default camera.
        controller = replace(run.controller(), camera_hfov_deg=hfov_deg)
        return ControlStage(
            layout=RoiLayout.preset(run.layout), tau=run.tau, controller=controller,
            speed_mps=run.robot.speed_mps,
        )  # fmt: skip

    @property
    def config(self) -> ControllerConfig:
        """The controller configuration in use."""
        return self._stage.controller.config

    @property
    def effective_config(self) -> ControllerConfig:
        """The configuration in effect: scaled for the camera (CameraInfo) and the speed."""
        return self._stage.controller.effective_config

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

    @property
    def camera_hfov_deg(self) -> float | None:
        """The camera's field of view from CameraInfo, degrees; None = none received yet."""
        return self._camera_hfov_deg

    def on_camera_info(
        self, *, height: int, width: int, k: Sequence[float], d: Sequence[float]
    ) -> bool:
        """Scale the gains for the camera of a sensor_msgs/CameraInfo (its focal length).

        The region taus of a narrower camera are larger for the same walls
        (:func:`taunav.config.control.at_camera`), and TauValues does not say which camera
        measured them. A field of view that differs from the one in use starts the cycle over
        (logged); a repeat changes nothing.

        Returns:
            False (logged) if the CameraInfo is unusable (not calibrated, K malformed).
        """
        intrinsics = _camera_info_intrinsics(
            self._problems, self.node_name, height=height, width=width, k=k, d=d
        )
        if intrinsics is None:
            return False
        hfov_deg = intrinsics.hfov_deg
        if _rescaled(self._camera_hfov_deg, hfov_deg):
            self._camera_hfov_deg = hfov_deg
            self._stage = self._make_stage(self._run, hfov_deg)
            self._log(_hfov_line(self.node_name, hfov_deg, self._run.laws.reference_hfov_deg))
        return True

    def reconfigure(self, run_config: RunConfig, options: NodeOptions) -> None:
        """Use new parameters; the cycle restarts with a fresh sense phase."""
        self._stage = self._make_stage(run_config, self._camera_hfov_deg)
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
            text = f"controller: the clock jumped back to {msg.stamp_s:.3f} s: cycle restarts"
            self._problems.report(_Problem.RESTART, text)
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
            self._problems.report(_Problem.SAMPLES, f"controller: TauValues samples dropped: {exc}")
            return None
        names = self._stage.layout.names
        if samples is None:
            self._problems.report(
                _Problem.SAMPLES,
                "controller: TauValues without per-feature samples (regions, counts, samples): "
                "nothing to pool; is the publisher taunav's tau_computation?",
            )
        elif samples.names != names:
            self._problems.report(
                _Problem.SAMPLES,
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
