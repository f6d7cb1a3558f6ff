"""The navigation pipeline: camera frame and stamp in, command and diagnostics out.

One object, used unchanged by ``taunav run`` / ``suite`` (the simulator feeds it), ``taunav
replay`` and the combined ROS node (both through :class:`taunav.ros.nodes.CombinedCore`); the
three-node ROS chain runs its three stages (:mod:`taunav.pipeline.stages`) one per node, with
the same seams, so it computes the same commands.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from taunav.control.spa import ControlOutput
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

__all__ = ["Pipeline", "PipelineStep"]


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
        )
        self._tau.set_intrinsics(intrinsics)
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
        """Start over: tracks and cycle."""
        self._flow.reset()
        self._control.reset()

    def reset_tracks(self) -> None:
        """Forget the previous frame only, where tracks cannot be followed.

        After a gap (frames skipped while turning), a size change or a camera restart.
        """
        self._flow.reset()

    def sense(
        self, frame: npt.NDArray[np.generic] | None, stamp_s: float
    ) -> tuple[FlowField | None, TauStageOutput | None]:
        """The flow and taus of one frame (None, None without a frame or before flow).

        Raises:
            InputError: For a frame the tracker cannot use.
        """
        flow = None if frame is None else self._flow.update(frame, stamp_s)
        return flow, None if flow is None else self._tau.update(flow)

    def act(self, taus: TauStageOutput | None, stamp_s: float) -> ControlOutput:
        """The controller's step at ``stamp_s`` with that frame's taus (None: none).

        Raises:
            InputError: For a non-finite stamp.
        """
        return self._control.step(None if taus is None else taus.samples, stamp_s)

    def step(self, frame: npt.NDArray[np.generic] | None, stamp_s: float) -> PipelineStep:
        """Advance the pipeline to ``stamp_s`` with this frame.

        Args:
            frame: The camera frame, or None when there is none (dropped, not rendered): the
                controller steps without flow; the next frame is tracked from the last one
                given, unless :meth:`reset_tracks` is called first.
            stamp_s: The frame's stamp, seconds, on the robot's clock.

        Raises:
            InputError: For a frame the tracker cannot use, or a non-finite stamp.
        """
        flow, taus = self.sense(frame, stamp_s)
        return PipelineStep(flow, taus, self.act(taus, stamp_s))
