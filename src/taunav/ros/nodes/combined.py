"""The combined node's core: image in, command out, in one process (the pipeline of ``run``)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Final

import cv2

from taunav.config import RunConfig
from taunav.config.perception import Derotation
from taunav.control.spa import Phase
from taunav.errors import InputError, TaunavError
from taunav.perception.draw import annotate_frame
from taunav.pipeline import Pipeline
from taunav.ros.convert import (
    ImageData,
    OpticalFlowData,
    TauValuesData,
    TwistData,
    array_to_image,
    command_to_twist,
    flow_to_wire,
)
from taunav.ros.nodes.common import (
    YawRateStatus,
    _CameraInput,
    _check_type,
    _decode,
    _default_log,
    _hfov_line,
    _Intrinsics,
    _Problem,
    _Problems,
    _rescaled,
    _resumed_after_gap,
    _Stamp,
    _stamp_problem,
    _StampGuard,
    _taus_message,
    _tick,
    _Watchdog,
    _YawRateInput,
    _YawRates,
)
from taunav.ros.params import NodeOptions

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

    from taunav.config.control import ControllerConfig
    from taunav.control.scene import Scene
    from taunav.control.spa import ControlOutput
    from taunav.perception.intrinsics import CameraIntrinsics
    from taunav.perception.roi import RoiLayout
    from taunav.pipeline import TauStage
    from taunav.ros.convert import CompressedImageData
    from taunav.ros.nodes.common import LogFn
    from taunav.types import FlowField, RoiTaus

__all__ = ["CombinedCore", "CombinedOutput"]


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
        yaw_rate: Where the frame's yaw rate came from (``YawRateStatus.value``: off,
            measured, held, missing, stale); missing and stale frames are not derotated.
        derotation: What the Tau stage did about the rotation
            (``DerotationStatus.value``: off, applied, no_yaw_rate, no_intrinsics), or None
            without flow.
    """

    twist: TwistData
    flow: OpticalFlowData | None
    taus: TauValuesData | None
    mode: str
    phase: str
    accepted: bool = True
    yaw_rate: str = YawRateStatus.OFF.value
    derotation: str | None = None


class CombinedCore(_CameraInput, _YawRateInput):
    """Image in, command out, in one process (the three nodes without the middleware between).

    The pipeline (:class:`taunav.pipeline.Pipeline`) that ``taunav run`` drives, behind stamp
    checks, decoding and the perception watchdog. Tau is measured from the camera's principal
    point: the intrinsics when known (:meth:`set_intrinsics`), else ``camera.principal_x_px`` /
    ``principal_y_px`` when set, else the image centre ``((W - 1) / 2, (H - 1) / 2)``.

    With ``perception.derotation = imu`` the adapter feeds the IMU's or odometry's yaw rate
    through :meth:`on_yaw_rate`, and each frame is derotated with the mean rate since the
    previous frame; a frame without a usable rate (none yet, or older than
    ``node.yaw_rate_max_age_s``) is used as measured, with a throttled warning and
    ``CombinedOutput.yaw_rate`` saying so (:class:`~taunav.ros.nodes.common.YawRateStatus`).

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
        self._intrinsics = _Intrinsics(log, owner=self.node_name)
        self._yaw = _YawRates(self._problems, owner=self.node_name)
        self._guard = _StampGuard()
        self._watchdog = _Watchdog(log, "combined")
        self._options = NodeOptions(undistort=undistort)
        self._run = run
        self._pipeline = self._build(run, undistort=undistort)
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
        if run_config == self._run and options.undistort == self._options.undistort:
            self._options = options  # node.yaw_rate_max_age_s: read at each frame
            return
        self._pipeline = self._build(run_config, undistort=options.undistort)
        self._size = None
        self._run, self._options = run_config, options

    @property
    def effective_config(self) -> ControllerConfig:
        """The controller configuration in effect: scaled for the camera and the speed."""
        return self._pipeline.control_stage.controller.effective_config

    @property
    def camera_hfov_deg(self) -> float:
        """The field of view the controller's gains are scaled for, degrees (``at_camera``)."""
        return self._hfov_deg(self._run)

    def _hfov_deg(self, run: RunConfig) -> float:
        """The intrinsics' field of view once known, else ``camera.hfov_deg`` of ``run``."""
        camera = self._intrinsics.camera
        return run.camera.hfov_deg if camera is None else camera.hfov_deg

    def _build(self, run: RunConfig, *, undistort: bool) -> Pipeline:
        """The pipeline of ``run``, its controller scaled for the camera of the intrinsics."""
        config = run.pipeline(undistort=undistort)
        controller = replace(config.controller, camera_hfov_deg=self._hfov_deg(run))
        pipeline = Pipeline(replace(config, controller=controller))
        pipeline.tau_stage.set_intrinsics(self._intrinsics.camera)
        return pipeline

    def set_intrinsics(self, intrinsics: CameraIntrinsics) -> None:
        """Measure tau from the calibrated principal point; scale the gains for its view.

        The controller's gains hold for a ``laws.reference_hfov_deg`` camera; the intrinsics
        give this camera's (:attr:`CameraIntrinsics.hfov_deg`). A field of view that differs
        from the one the controller is scaled for starts the pipeline over with the gains
        scaled (logged): CameraInfo normally arrives with the first images, so this happens
        once, before the robot has moved.

        Raises:
            InputError: If ``intrinsics`` is not a CameraIntrinsics.
        """
        super().set_intrinsics(intrinsics)
        hfov_deg = self.camera_hfov_deg
        if not _rescaled(self._pipeline.control_stage.controller.config.camera_hfov_deg, hfov_deg):
            return
        self._pipeline = self._build(self._run, undistort=self._options.undistort)
        self._size = None
        self._log(_hfov_line(self.node_name, hfov_deg, self._run.laws.reference_hfov_deg))

    def reset(self) -> None:
        """Start over: tracks, cycle and stamps."""
        self._pipeline.reset()
        self._guard.reset()
        self._yaw.reset()
        self._size = None
        self._output = None

    def _tau_stage(self) -> TauStage:
        return self._pipeline.tau_stage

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
            self._problems.report(_Problem.IMAGE, f"combined: image dropped: {exc}")
            return self._hold()
        verdict = self._guard.check(msg.stamp_s, clock_reset_s=self._run.safety.clock_reset_s)
        if verdict in (_Stamp.INVALID, _Stamp.STALE):
            _stamp_problem(self._problems, "combined image", verdict, msg.stamp_s,
                           self._guard.last_s)  # fmt: skip
            return self._hold()
        if verdict is _Stamp.RESTART:
            text = f"combined: the clock jumped back to {msg.stamp_s:.3f} s: starting over"
            self._problems.report(_Problem.RESTART, text)
            self._pipeline.reset()
            self._yaw.reset()  # samples of the old clock would pass as recent
        elif _resumed_after_gap(self._problems, "combined", self._guard, msg.stamp_s,
                                self._run.safety.lost_timeout_s):  # fmt: skip
            self._pipeline.reset_tracks()
        if self._size is not None and frame.shape != self._size:
            self._problems.report(
                _Problem.SIZE,
                f"combined: image size changed from {self._size[1]}x{self._size[0]} to "
                f"{frame.shape[1]}x{frame.shape[0]}: tracks reset",
            )
            self._pipeline.reset_tracks()
        self._size = frame.shape
        self._guard.accept(msg.stamp_s)
        height, width = frame.shape
        self.principal_point_px(width=width, height=height)
        yaw_rate, yaw_status = None, YawRateStatus.OFF
        if self._run.perception.derotation is Derotation.IMU:
            max_age_s = self._options.yaw_rate_max_age_s
            yaw_rate, yaw_status = self._yaw.frame(msg.stamp_s, max_age_s=max_age_s)
        try:
            _, out = self._pipeline.sense(frame, msg.stamp_s, yaw_rate_radps=yaw_rate)
        except (TaunavError, cv2.error) as exc:
            self._problems.report(_Problem.IMAGE, f"combined: image dropped: {exc}")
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
            yaw_rate=yaw_status.value,
            derotation=None if out is None else out.derotation.value,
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
