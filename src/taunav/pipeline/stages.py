"""The three stages of the navigation pipeline and their seams (thesis 4.2 and 5; Algorithm 1).

The thesis splits navigation into three ROS nodes: Optical Flow (frames -> OpticalFlow),
Tau Computation (OpticalFlow -> TauValues) and Controller (TauValues -> Twist). Each stage here
is one of them, pure and clocked by the frame stamps; the in-process pipeline
(:class:`~taunav.pipeline.Pipeline`) chains the same three objects, and the ROS nodes run one
each with the middleware between. What crosses a seam is rounded to what the wire carries, in
process too, so a chain of three nodes and one process compute the same commands, bit for bit:

- flow -> tau: the OpticalFlow message holds float32 points and velocities (fig. 5.4), so
  :class:`FlowStage` rounds its field to float32 (:func:`flow_at_wire_precision`);
- tau -> control: TauValues carries, besides the thesis's per-frame region taus (fig. 5.8), the
  frame's per-feature taus region by region (``counts``, ``samples``: float32), so
  :class:`TauStage` rounds its :class:`~taunav.perception.FrameSamples` to float32.

**Pooling rule** (one for every consumer): a sense phase pools the per-feature taus of all its
frames per region and takes one trimmed mean per region at its end, missing (-1 on the wire)
when fewer than ``tau.min_count`` remain: Algorithm 1's ``all_TTT`` (the collection of the
sense phase's tau values "and information about their distribution", thesis 3.2) reduced with
the filtering of section 5.2 / Listing 5.1. The per-frame rule of section 5.2 (trim, average,
-1 below the count, on one frame) gives the contract fields of TauValues, for the thesis's
consumers and for plots; a pool of per-frame means would weigh a frame with 3 features like
one with 300, and leave the centre region (1/12 of the width) missing most of the time.

**Principal point** (one default for every consumer): tau is measured from the camera's
intrinsics when known (CameraInfo, ``--camera-info``), else from ``principal_point_px`` when
given (``camera.principal_x_px`` / ``principal_y_px``), else from the image centre
``((W - 1) / 2, (H - 1) / 2)`` in OpenCV pixel coordinates (pixel centres at integers).

**Derotation** (``perception.derotation``): with ``imu`` the Tau stage removes the rotational
flow of the measured yaw rate (the mean over the field's interval) from each feature's flow
before tau (:func:`~taunav.perception.derotation.derotate_flow`, after undistortion: the
rotation is a pinhole homography). It needs the focal length, so the intrinsics (CameraInfo,
``--camera-info``, or the simulator's camera). A field that comes without a yaw rate, or
before the intrinsics are known, is used as measured, never derotated by zero: the stage warns
once per cause and says so in :attr:`TauStageOutput.derotation` and :attr:`TauStage.
derotation_stats`.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from taunav.config.perception import Derotation
from taunav.config.run import PipelineConfig, check_optional_point
from taunav.control.scene import Scene
from taunav.control.spa import DEFAULT_SPEED_MPS, ControlOutput, Phase, SpaController
from taunav.errors import InputError
from taunav.perception.accumulate import FrameSamples, TauAccumulator, frame_samples
from taunav.perception.derotation import derotate_flow
from taunav.perception.flow import FeatureTracker, TrackerConfig
from taunav.perception.intrinsics import CameraIntrinsics, undistort_flow
from taunav.perception.roi import RegionTaus, RoiLayout, TauFilterConfig
from taunav.types import Command, FlowField

if TYPE_CHECKING:
    import numpy.typing as npt

    from taunav.config.control import ControllerConfig

__all__ = [
    "ControlStage",
    "DerotationStatus",
    "FlowStage",
    "PipelineConfig",
    "TauStage",
    "TauStageOutput",
    "flow_at_wire_precision",
]


def _float32(values: npt.NDArray[np.floating]) -> npt.NDArray[np.float64]:
    return np.asarray(values, dtype=np.float32).astype(np.float64)


def flow_at_wire_precision(field: FlowField) -> FlowField:
    """The flow field with its points and velocities rounded to float32 (OpticalFlow.msg)."""
    return FlowField(
        width_px=field.width_px,
        height_px=field.height_px,
        dt_s=field.dt_s,
        x_px=_float32(field.x_px),
        y_px=_float32(field.y_px),
        vx_pxps=_float32(field.vx_pxps),
        vy_pxps=_float32(field.vy_pxps),
        stamp_s=field.stamp_s,
    )


class FlowStage:
    """Frames in, sparse flow out at wire precision (the Optical Flow node, thesis 5.1).

    A repeated frame is no measurement: a frame bit-identical to the previous one, after a flow
    that saw features, gives no flow (None), as a dropped frame does. A real camera's noise
    makes two frames differ even at rest; only a stuck driver repeats one bit for bit, so a
    frozen camera reads as blind (the controller holds still while frames with no flow come as
    it moves, ``SpaController``: BLIND_FRAMES). A camera at rest in a noiseless simulation
    repeats its frames too: that is why a repeat gives no flow rather than a field with no
    feature (which the controller counts as blind even at rest, e.g. a black frame). The
    tracker still sees every frame (its tracks and stamps go on as without the test), and the
    first repeat after a flow without features (e.g. the first view after a black frame) is
    tracked as usual, so a camera that comes back while the robot stands still is seen again.

    Args:
        config: Feature tracker options.
    """

    def __init__(self, config: TrackerConfig | None = None) -> None:
        self._tracker = FeatureTracker(config=config)
        self._previous: npt.NDArray[np.generic] | None = None
        self._measured = False  # the latest flow returned saw features
        self._repeated = False

    @property
    def tracker(self) -> FeatureTracker:
        """The feature tracker (its ``stats``)."""
        return self._tracker

    @property
    def repeated(self) -> bool:
        """Whether the latest frame was a repeat of the previous one that gave no flow."""
        return self._repeated

    def reset(self) -> None:
        """Forget the previous frame: the next one starts new tracks (and gives no flow).

        The repeat test still compares the next frame with the last one seen: a camera that
        moved on through a gap (frames skipped while turning) delivers a new view, a frozen
        one the same.
        """
        self._tracker.reset()
        self._repeated = False

    def update(self, frame: npt.NDArray[np.generic], stamp_s: float) -> FlowField | None:
        """Flow from the previous frame to this one, float32-rounded; None for the first.

        None too for a repeated frame (class docstring).

        Raises:
            InputError: For a frame the tracker cannot use (see :class:`FeatureTracker`).
        """
        previous = self._previous
        repeated = (
            self._measured
            and previous is not None
            and isinstance(frame, np.ndarray)
            and frame.shape == previous.shape
            and frame.dtype == previous.dtype
            and np.array_equal(frame, previous)
        )
        flow = self._tracker.update(frame, stamp_s)
        self._repeated = repeated
        if repeated:
            return None
        self._previous = np.array(frame, copy=True)
        self._measured = flow is not None and flow.size > 0
        return None if flow is None else flow_at_wire_precision(flow)


class DerotationStatus(Enum):
    """What the Tau stage did about the camera's rotation for one field."""

    #: ``perception.derotation = none``: the flow as measured.
    OFF = "off"
    #: The rotational flow of the given yaw rate was removed.
    APPLIED = "applied"
    #: Derotation asked for, but no yaw rate came with the field: the flow as measured.
    NO_YAW_RATE = "no_yaw_rate"
    #: Derotation asked for, but the focal length is unknown (no intrinsics yet).
    NO_INTRINSICS = "no_intrinsics"


_DEROTATION_WARNINGS = {
    DerotationStatus.NO_YAW_RATE: (
        "perception.derotation=imu but a flow field came without a yaw rate (no IMU or "
        "odometry reading for its interval); its taus are computed from the flow as measured, "
        "rotation included"
    ),
    DerotationStatus.NO_INTRINSICS: (
        "perception.derotation=imu needs the camera's focal length, but no intrinsics are "
        "known (CameraInfo or --camera-info); the flow is used as measured, rotation included"
    ),
}


@dataclass(frozen=True)
class TauStageOutput:
    """What the Tau Computation stage makes of one flow field.

    Attributes:
        samples: Per-feature taus by region, float32-rounded: what the controller pools.
        field: The flow the taus were computed from (undistorted and derotated when asked).
        derotation: Whether the rotation was removed (:class:`DerotationStatus`).
        layout: The regions of ``samples``.
        config: The trim and minimum count of :attr:`frame_taus`.
    """

    samples: FrameSamples
    field: FlowField
    derotation: DerotationStatus
    layout: RoiLayout = dataclass_field(repr=False)
    config: TauFilterConfig = dataclass_field(repr=False)

    @functools.cached_property
    def frame_taus(self) -> RegionTaus:
        """The thesis's per-frame region taus of the samples: TauValues' contract fields.

        Section 5.2: trim, average, missing below ``tau.min_count``. Computed when first
        asked: the controller pools the samples and never reads these, and they cost a third
        of the tau stage's time per frame (the ROS nodes publish them).
        """
        one_frame = TauAccumulator(self.layout, config=self.config)
        one_frame.add(self.samples)
        return one_frame.result_regions()


class TauStage:
    """Flow in, per-feature and per-frame region taus out (the Tau Computation node, 5.2).

    Args:
        layout: Regions.
        config: Trim, minimum count and feature position.
        principal_point_px: (cx, cy) when no intrinsics are known; None (or a None component)
            = the image centre (along that axis).
        undistort: Undistort feature positions with the intrinsics' distortion before tau.
        derotation: Remove the rotational flow of the measured yaw rate before tau (module
            docstring); needs the intrinsics and a yaw rate with each field.
    """

    def __init__(
        self,
        *,
        layout: RoiLayout,
        config: TauFilterConfig,
        principal_point_px: tuple[float | None, float | None] | None = None,
        undistort: bool = False,
        derotation: Derotation = Derotation.NONE,
    ) -> None:
        self._layout = layout
        self._config = config
        self._fixed_point = check_optional_point("TauStage", principal_point_px) or (None, None)
        self._undistort = undistort
        self._intrinsics: CameraIntrinsics | None = None
        given: object = derotation
        if not isinstance(given, Derotation):
            msg = f"TauStage derotation: expected a Derotation, got {given!r}"
            raise InputError(msg)
        self._derotation = derotation
        self._derotation_stats = {status.value: 0 for status in DerotationStatus}
        self._warned: set[DerotationStatus] = set()

    @property
    def layout(self) -> RoiLayout:
        """The regions."""
        return self._layout

    @property
    def config(self) -> TauFilterConfig:
        """The filtering options."""
        return self._config

    @property
    def intrinsics(self) -> CameraIntrinsics | None:
        """The camera intrinsics, once known."""
        return self._intrinsics

    @property
    def undistort(self) -> bool:
        """Whether feature positions are undistorted before tau."""
        return self._undistort

    @property
    def derotation(self) -> Derotation:
        """Whether the rotational flow of the measured yaw rate is removed before tau."""
        return self._derotation

    @property
    def derotation_stats(self) -> dict[str, int]:
        """Fields by :class:`DerotationStatus` value since construction (a copy)."""
        return dict(self._derotation_stats)

    def set_intrinsics(self, intrinsics: CameraIntrinsics | None) -> None:
        """Measure tau from these intrinsics' principal point (None: back to the default)."""
        given: object = intrinsics
        if given is not None and not isinstance(given, CameraIntrinsics):
            msg = f"set_intrinsics: expected CameraIntrinsics, got {type(given).__name__}"
            raise InputError(msg)
        self._intrinsics = intrinsics

    def principal_point_px(self, *, width: int, height: int) -> tuple[float, float]:
        """The (cx, cy) tau is measured from in an image of this size (module docstring)."""
        if self._intrinsics is not None:
            return self._intrinsics.principal_point_px(width=width, height=height)
        cx, cy = self._fixed_point
        return (
            (width - 1) / 2.0 if cx is None else cx,
            (height - 1) / 2.0 if cy is None else cy,
        )

    def update(self, field: FlowField, *, yaw_rate_radps: float | None = None) -> TauStageOutput:
        """Per-feature taus of one flow field by region, and its per-frame region taus.

        Args:
            field: The flow field.
            yaw_rate_radps: The camera's mean yaw rate over the field's interval, rad/s,
                counter-clockwise from above positive; used with ``derotation = imu`` only.
                None = not measured: the field is used as measured (warned once).

        Raises:
            InputError: For a yaw rate that is not a finite number.
        """
        if self._undistort and self._intrinsics is not None:
            field = undistort_flow(field, self._intrinsics)
        point = self.principal_point_px(width=field.width_px, height=field.height_px)
        status = DerotationStatus.OFF
        if self._derotation is Derotation.IMU:
            status, field = self._derotate(field, yaw_rate_radps, point)
        samples = frame_samples(
            field,
            layout=self._layout,
            principal_point_px=point,
            position=self._config.feature_position,
            approach_min_pxps=self._config.approach_min_pxps,
            approach_fraction=self._config.approach_fraction,
        ).as_float32()
        return TauStageOutput(samples, field, status, layout=self._layout, config=self._config)

    def _derotate(
        self, field: FlowField, yaw_rate_radps: float | None, point: tuple[float, float]
    ) -> tuple[DerotationStatus, FlowField]:
        if yaw_rate_radps is None:
            status = DerotationStatus.NO_YAW_RATE
        elif self._intrinsics is None:
            status = DerotationStatus.NO_INTRINSICS
        else:
            scaled = self._intrinsics.scaled_to(width=field.width_px, height=field.height_px)
            field = derotate_flow(
                field, yaw_rate_radps=yaw_rate_radps, focal_px=scaled.fx, principal_point_px=point
            )
            status = DerotationStatus.APPLIED
        self._derotation_stats[status.value] += 1
        if status in _DEROTATION_WARNINGS and status not in self._warned:
            self._warned.add(status)
            text = _DEROTATION_WARNINGS[status]
            warnings.warn(f"TauStage: {text} (warned once per stage)", UserWarning, stacklevel=3)
        return status, field


class ControlStage:
    """Per-frame samples in, commands out (the Controller node; Algorithm 1).

    The Sense-Perceive-Act controller with a :class:`~taunav.perception.TauAccumulator` as
    its pool: the pooling rule of the module docstring.

    The cycle starts at the first frame with samples (after construction or :meth:`reset`):
    before it the stage commands a stop (mode ``lost``) without stepping the controller. That
    is what a Controller node sees (its first TauValues is the first frame with flow), so the
    chain of nodes, the combined node and ``taunav run`` run the same cycle on the same stamps.

    Args:
        layout: Regions of the samples it is given.
        tau: Trim and minimum count of the pool.
        controller: Controller configuration.
        speed_mps: Cruising speed, m/s.
    """

    def __init__(
        self,
        *,
        layout: RoiLayout,
        tau: TauFilterConfig,
        controller: ControllerConfig,
        speed_mps: float = DEFAULT_SPEED_MPS,
    ) -> None:
        self._layout = layout
        self._pool = TauAccumulator(layout, config=tau)
        self._controller = SpaController(controller, accumulator=self._pool, speed_mps=speed_mps)
        self._started = False

    @property
    def controller(self) -> SpaController:
        """The Sense-Perceive-Act controller (mode, phase, configuration)."""
        return self._controller

    @property
    def layout(self) -> RoiLayout:
        """The regions it pools."""
        return self._layout

    def needs_frame(self, stamp_s: float) -> bool:
        """Whether the step at ``stamp_s`` can use that frame's samples (SpaController)."""
        return self._controller.needs_frame(stamp_s)

    @property
    def started(self) -> bool:
        """Whether the cycle has started (a frame with samples arrived since the last reset)."""
        return self._started

    def reset(self) -> None:
        """Start over: the cycle starts again at the next frame with samples."""
        self._controller.reset()
        self._started = False

    def step(self, samples: FrameSamples | None, stamp_s: float) -> ControlOutput:
        """Advance the cycle to ``stamp_s`` with this frame's samples (None: none).

        Returns:
            The controller's output; before the cycle has started, a stop in mode ``lost``.

        Raises:
            InputError: For samples of another layout, or a non-finite stamp.
        """
        if samples is not None and samples.names != self._layout.names:
            msg = (
                f"ControlStage.step: samples of regions {list(samples.names)}, the layout has "
                f"{list(self._layout.names)}"
            )
            raise InputError(msg)
        stamp = float(stamp_s)
        if not math.isfinite(stamp):
            msg = f"ControlStage.step stamp_s: expected a finite number, got {stamp_s!r}"
            raise InputError(msg)
        if not self._started:
            if samples is None:
                spa = self._controller.config.spa
                return ControlOutput(
                    command=Command(0.0, 0.0),
                    phase=Phase.SENSE if spa.enabled else Phase.CONTINUOUS,
                    mode=Scene.LOST,
                    stopped=True,
                )
            self._started = True
        return self._controller.step(samples, stamp)
