"""The navigation pipeline: camera frame and stamp in, command and diagnostics out.

One object, used unchanged by ``taunav run`` / ``suite`` (the simulator feeds it), ``taunav
replay`` and the combined ROS node (both through :class:`taunav.ros.nodes.CombinedCore`); the
three-node ROS chain runs its three stages (:mod:`taunav.pipeline.stages`) one per node, with
the same seams, so it computes the same commands.

With ``perception.derotation = imu`` each step may carry the yaw rate measured since the
previous step (a gyro or odometry reading, the mean over that interval): the pipeline
integrates the readings into the rotation over each flow field's interval, which may span
several steps (frames dropped or skipped), and hands the Tau stage its mean rate. A field whose
interval lacks a reading goes to the Tau stage without one (it warns and uses the flow as
measured).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from taunav.config.perception import Derotation
from taunav.control.spa import ControlOutput
from taunav.errors import InputError
from taunav.perception.roi import RoiLayout
from taunav.pipeline.stages import (
    ControlStage,
    FlowStage,
    PipelineConfig,
    TauStage,
    TauStageOutput,
)
from taunav.types import FlowField

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

    from taunav.perception.intrinsics import CameraIntrinsics

__all__ = ["Pipeline", "PipelineStep", "YawRateIntegral"]


@dataclass(frozen=True)
class PipelineStep:
    """What the pipeline made of one frame.

    Attributes:
        flow: Flow from the previous frame (float32-rounded, as on the wire), or None: the
            first frame, the first after a gap, or no frame.
        taus: The Tau stage's output for ``flow`` (per-feature samples, per-frame region
            taus, the flow they were computed from), or None without flow.
        output: The controller's decision: command, phase, mode, the pooled region taus on a
            perceive step.
    """

    flow: FlowField | None
    taus: TauStageOutput | None
    output: ControlOutput


class Pipeline:
    """FlowStage -> TauStage -> ControlStage on the frames of one camera.

    Args:
        config: The sections it uses; None = defaults.
        intrinsics: Camera intrinsics (principal point, distortion); None = the configured or
            default principal point, no undistortion.
    """

    def __init__(
        self,
        config: PipelineConfig | None = None,
        *,
        intrinsics: CameraIntrinsics | None = None,
    ) -> None:
        cfg = PipelineConfig() if config is None else config
        layout = RoiLayout.preset(cfg.layout)
        self._config = cfg
        self._flow = FlowStage(cfg.perception)
        self._tau = TauStage(
            layout=layout,
            config=cfg.tau,
            principal_point_px=cfg.principal_point_px,
            undistort=cfg.undistort,
            derotation=cfg.perception.derotation,
        )
        self._tau.set_intrinsics(intrinsics)
        self._gyro = YawRateIntegral()
        self._control = ControlStage(
            layout=layout, tau=cfg.tau, controller=cfg.controller, speed_mps=cfg.speed_mps
        )

    @property
    def config(self) -> PipelineConfig:
        """The configuration in use."""
        return self._config

    @property
    def flow_stage(self) -> FlowStage:
        """The Optical Flow stage."""
        return self._flow

    @property
    def tau_stage(self) -> TauStage:
        """The Tau Computation stage."""
        return self._tau

    @property
    def control_stage(self) -> ControlStage:
        """The Controller stage."""
        return self._control

    @property
    def layout(self) -> RoiLayout:
        """The regions."""
        return self._tau.layout

    def needs_frame(self, stamp_s: float) -> bool:
        """Whether the step at ``stamp_s`` can use its frame (else pass None: nothing changes)."""
        return self._control.needs_frame(stamp_s)

    def reset(self) -> None:
        """Start over: tracks, cycle and the yaw-rate integral."""
        self._flow.reset()
        self._control.reset()
        self._gyro = YawRateIntegral()

    def reset_tracks(self) -> None:
        """Forget the previous frame only, where tracks cannot be followed.

        After a gap (frames skipped while turning), a size change or a camera restart.
        """
        self._flow.reset()

    def sense(
        self,
        frame: npt.NDArray[np.generic] | None,
        stamp_s: float,
        *,
        yaw_rate_radps: float | None = None,
    ) -> tuple[FlowField | None, TauStageOutput | None]:
        """The flow and taus of one frame (None, None without a frame or before flow).

        Args:
            frame: The camera frame, or None.
            stamp_s: Its stamp, seconds.
            yaw_rate_radps: The mean yaw rate since the previous step, rad/s (module
                docstring); None = not measured. Used with ``perception.derotation = imu``.

        Raises:
            InputError: For a frame the tracker cannot use, or a non-finite yaw rate.
        """
        derotating = self._tau.derotation is Derotation.IMU
        if derotating:
            self._gyro.add(stamp_s, yaw_rate_radps)
        flow = None if frame is None else self._flow.update(frame, stamp_s)
        mean_rate = None
        if derotating and frame is not None:
            mean_rate = self._gyro.frame(stamp_s)
        if flow is None:
            return None, None
        return flow, self._tau.update(flow, yaw_rate_radps=mean_rate)

    def act(self, taus: TauStageOutput | None, stamp_s: float) -> ControlOutput:
        """The controller's step at ``stamp_s`` with that frame's taus (None: none).

        Raises:
            InputError: For a non-finite stamp.
        """
        return self._control.step(None if taus is None else taus.samples, stamp_s)

    def step(
        self,
        frame: npt.NDArray[np.generic] | None,
        stamp_s: float,
        *,
        yaw_rate_radps: float | None = None,
    ) -> PipelineStep:
        """Advance the pipeline to ``stamp_s`` with this frame.

        Args:
            frame: The camera frame, or None when there is none (dropped, not rendered): the
                controller steps without flow; the next frame is tracked from the last one
                given, unless :meth:`reset_tracks` is called first.
            stamp_s: The frame's stamp, seconds, on the robot's clock.
            yaw_rate_radps: The robot's mean yaw rate since the previous step (a gyro's
                reading over the frame interval), rad/s, counter-clockwise from above
                positive; None = not measured. Used with ``perception.derotation = imu``.

        Raises:
            InputError: For a frame the tracker cannot use, a non-finite stamp or yaw rate.
        """
        flow, taus = self.sense(frame, stamp_s, yaw_rate_radps=yaw_rate_radps)
        return PipelineStep(flow, taus, self.act(taus, stamp_s))


class YawRateIntegral:
    """The rotation since the last frame, from per-step mean yaw rates (module docstring).

    The one accumulator of yaw-rate readings between frames: the pipeline feeds it one reading
    per step; the ROS nodes feed it every IMU or odometry sample as it arrives (each the mean
    rate since the sample before), then take :meth:`frame` at each frame.
    """

    def __init__(self) -> None:
        self._stamp_s: float | None = None  # of the latest step
        self._angle_rad = 0.0  # integrated since the latest frame
        self._since_s = 0.0  # time covered since the latest frame
        self._complete = False  # every step since the latest frame had a reading

    def add(self, stamp_s: float, yaw_rate_radps: float | None) -> None:
        """Integrate the reading of the step at ``stamp_s`` (the mean since the one before)."""
        if yaw_rate_radps is not None:
            rate = float(yaw_rate_radps)
            if isinstance(yaw_rate_radps, bool) or not math.isfinite(rate):
                msg = f"yaw_rate_radps: expected a finite number or None, got {yaw_rate_radps!r}"
                raise InputError(msg)
        stamp = float(stamp_s)
        last, self._stamp_s = self._stamp_s, stamp
        if last is None or not math.isfinite(stamp) or not stamp > last:
            return
        if yaw_rate_radps is None:
            self._complete = False
            return
        self._angle_rad += float(yaw_rate_radps) * (stamp - last)
        self._since_s += stamp - last

    def frame(self, stamp_s: float) -> float | None:
        """The mean yaw rate since the previous frame (None if unknown); starts the next."""
        rate = self._angle_rad / self._since_s if self._complete and self._since_s > 0 else None
        self._angle_rad, self._since_s = 0.0, 0.0
        self._complete = math.isfinite(float(stamp_s))
        return rate
