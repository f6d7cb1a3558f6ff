"""The Tau Computation node's core (thesis 5.2): OpticalFlow in, TauValues (per frame) out."""

from __future__ import annotations

from typing import TYPE_CHECKING, Final

from taunav.config.perception import Derotation, TrackerConfig
from taunav.errors import TaunavError
from taunav.perception.roi import LayoutPreset, RoiLayout, TauFilterConfig
from taunav.perception.tau import check_principal_point
from taunav.pipeline import TauStage
from taunav.ros.convert import flow_from_wire
from taunav.ros.nodes.common import (
    _CameraInput,
    _check_type,
    _default_log,
    _Intrinsics,
    _Problem,
    _Problems,
    _run_with,
    _Stamp,
    _stamp_problem,
    _StampGuard,
    _taus_message,
    _YawRateInput,
    _YawRates,
)
from taunav.ros.params import NodeOptions

if TYPE_CHECKING:
    from taunav.config import RunConfig
    from taunav.ros.convert import OpticalFlowData, TauValuesData
    from taunav.ros.nodes.common import LogFn

__all__ = ["TauCore"]


class TauCore(_CameraInput, _YawRateInput):
    """The Tau Computation node (thesis 5.2): OpticalFlow in, TauValues (per frame) out.

    The pipeline's :class:`~taunav.pipeline.TauStage`: each TauValues holds the thesis's
    per-frame region taus and the frame's per-feature samples, which the Controller pools, and
    how many of the frame's features have no sample (``unmeasured``: still, or outside every
    region), so the Controller tells a still view from a blind camera.

    With ``perception.derotation = imu`` the adapter feeds the IMU's or odometry's yaw rate
    through :meth:`on_yaw_rate`; each OpticalFlow is derotated with the mean rate of the
    samples since the previous one, and one without a usable rate (none yet, or older than
    ``node.yaw_rate_max_age_s``) is used as measured, with a throttled warning
    (:attr:`yaw_rate_stats`; the stage's :attr:`derotation_stats`).

    Args:
        layout: Regions; None = the reference rectangles (parameter ``layout``, a preset).
        config: Trim and minimum count (parameters ``tau.*``); None = defaults.
        principal_point_px: (cx, cy) origin of tau in pixels; None = the image centre
            ``((W - 1) / 2, (H - 1) / 2)``. Intrinsics (:meth:`set_intrinsics`) replace it.
        undistort: Undistort feature positions with the intrinsics' distortion before tau
            (parameter ``node.undistort``).
        derotation: Remove the rotational flow of the measured yaw rate before tau
            (parameter ``perception.derotation``).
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
        derotation: Derotation = Derotation.NONE,
        log: LogFn = _default_log,
    ) -> None:
        tau_config = TauFilterConfig() if config is None else config
        _check_type("TauCore config", tau_config, TauFilterConfig)
        chosen = RoiLayout.reference() if layout is None else layout
        _check_type("TauCore layout", chosen, RoiLayout)
        preset = _preset_of(chosen)
        self._custom_layout = None if preset is not None else chosen
        self._run = _run_with(
            tau=tau_config,
            layout=preset or LayoutPreset.REFERENCE,
            perception=TrackerConfig(derotation=derotation),
        )
        self._options = NodeOptions(undistort=undistort)
        self._fixed_point = (
            None
            if principal_point_px is None
            else check_principal_point(principal_point_px, width_px=1, height_px=1)
        )
        self._stage = self._make_stage(chosen)
        self._log = log
        self._problems = _Problems(log)
        self._intrinsics = _Intrinsics(log, owner=self.node_name)
        self._yaw = _YawRates(self._problems, owner=self.node_name)
        self._guard = _StampGuard()

    def _make_stage(self, layout: RoiLayout) -> TauStage:
        return TauStage(
            layout=layout,
            config=self._run.tau,
            principal_point_px=self._fixed_point,
            undistort=self._options.undistort,
            derotation=self._run.perception.derotation,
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
    def run_config(self) -> RunConfig:
        """The configuration the node's parameters address."""
        return self._run

    @property
    def options(self) -> NodeOptions:
        """The node options."""
        return self._options

    @property
    def derotation_stats(self) -> dict[str, int]:
        """Fields by DerotationStatus value since the last reconfiguration (the stage's)."""
        return self._stage.derotation_stats

    def reconfigure(self, run_config: RunConfig, options: NodeOptions) -> None:
        """Use new parameters; a new ``layout`` preset replaces a custom layout."""
        layout = self._stage.layout
        if run_config.layout is not self._run.layout or self._custom_layout is None:
            layout = RoiLayout.preset(run_config.layout)
            self._custom_layout = None
        self._run, self._options = run_config, options
        self._stage = self._make_stage(layout)
        self._stage.set_intrinsics(self._intrinsics.camera)

    def _tau_stage(self) -> TauStage:
        return self._stage

    def on_flow(self, msg: OpticalFlowData) -> TauValuesData | None:
        """Region taus of one frame (thesis 5.2), or None for an unusable message (logged)."""
        try:
            field = flow_from_wire(msg)
        except TaunavError as exc:
            self._problems.report(_Problem.FLOW, f"tau_computation: OpticalFlow dropped: {exc}")
            return None
        verdict = self._guard.check(field.stamp_s, clock_reset_s=self._run.safety.clock_reset_s)
        if verdict is _Stamp.STALE:
            _stamp_problem(self._problems, "tau_computation OpticalFlow", verdict, field.stamp_s,
                           self._guard.last_s)  # fmt: skip
            return None
        self._guard.accept(field.stamp_s)
        self.principal_point_px(width=field.width_px, height=field.height_px)
        yaw_rate = None
        if self._run.perception.derotation is Derotation.IMU:
            max_age_s = self._options.yaw_rate_max_age_s
            yaw_rate, _ = self._yaw.frame(field.stamp_s, max_age_s=max_age_s)
        out = self._stage.update(field, yaw_rate_radps=yaw_rate)
        self._problems.recovered()
        return _taus_message(out, height=msg.height, width=msg.width, frame_id=msg.frame_id)


def _preset_of(layout: RoiLayout) -> LayoutPreset | None:
    for preset in LayoutPreset:
        if RoiLayout.preset(preset) == layout:
            return preset
    return None
