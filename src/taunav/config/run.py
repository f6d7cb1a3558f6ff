"""The whole configuration of a run: every section, and the pipeline's part of it.

:class:`RunConfig` is the tree the dotted keys of ``--set`` / ``--config`` address (the
machinery is :mod:`taunav.config.overrides`); :class:`PipelineConfig` is what the navigation
pipeline uses (:meth:`RunConfig.pipeline`), the same on a robot and in the simulator.
"""

from __future__ import annotations

import math
from dataclasses import field
from enum import Enum
from typing import TYPE_CHECKING, Annotated, Any

from pydantic import BeforeValidator, Field

from taunav.config.camera import CameraConfig
from taunav.config.control import (
    ControllerConfig,
    LawsConfig,
    MoversConfig,
    ObstacleConfig,
    RecoveryConfig,
    SafetyConfig,
    SceneConfig,
    SpaConfig,
)
from taunav.config.overrides import apply_overrides
from taunav.config.perception import LayoutPreset, TauFilterConfig, TrackerConfig
from taunav.config.robot import RobotConfig
from taunav.config.section import config_section
from taunav.config.sensor import SensorConfig
from taunav.errors import ConfigError

if TYPE_CHECKING:
    from collections.abc import Mapping

__all__ = [
    "DEFAULT_SPEED_MPS",
    "MipFilter",
    "PipelineConfig",
    "RunConfig",
    "SimConfig",
    "check_optional_point",
    "run_config",
]

#: Forward speed of the controller when the caller gives none, m/s (thesis 3.2.1).
DEFAULT_SPEED_MPS = 0.5


class MipFilter(Enum):
    """How the renderer filters textures between mip levels.

    Levels are chosen per image column from the texel footprint along u (along the surface) and
    along v (up the surface) separately.
    """

    #: The next coarser level on each axis (never aliases, slightly soft): one texture fetch.
    NEAREST = "nearest"
    #: Blend the two nearest levels along u (the axis whose footprint changes fast on walls seen
    #: at an angle), next coarser level along v: two fetches.
    LINEAR_U = "linear-u"
    #: Blend the nearest levels along both axes (full trilinear): four fetches.
    LINEAR = "linear"


def check_optional_point(owner: str, point: object) -> tuple[float | None, float | None] | None:
    """A principal point override: None, or (cx, cy) with each a finite pixel value or None.

    Raises:
        ConfigError: Naming ``owner``, for anything else.
    """
    if point is None:
        return None
    if not isinstance(point, (tuple, list)) or len(point) != 2:
        msg = f"{owner}.principal_point_px: expected (cx, cy) in pixels, got {point!r}"
        raise ConfigError(msg)
    checked: list[float | None] = []
    for value in point:
        if value is None:
            checked.append(None)
            continue
        number = float(value) if isinstance(value, (int, float)) else math.nan
        if isinstance(value, bool) or not math.isfinite(number):
            msg = f"{owner}.principal_point_px: expected finite pixels or None, got {point!r}"
            raise ConfigError(msg)
        checked.append(number)
    return checked[0], checked[1]


def _principal_point(point: object) -> object:
    return check_optional_point("PipelineConfig", point)


@config_section()
class PipelineConfig:
    """The sections of the configuration the pipeline uses (``RunConfig.pipeline()``)."""

    perception: TrackerConfig = field(default_factory=TrackerConfig)
    """Feature tracker (``perception.*``)."""
    tau: TauFilterConfig = field(default_factory=TauFilterConfig)
    """Region filtering (``tau.*``)."""
    layout: LayoutPreset = LayoutPreset.REFERENCE
    """Region layout preset (``layout``)."""
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    """Sense-Perceive-Act controller (``spa``, ``laws``, ``scene``, ``safety``, ``obstacle``)."""
    speed_mps: float = DEFAULT_SPEED_MPS
    """Cruising speed the controller commands (``robot.speed_mps``), m/s."""
    principal_point_px: Annotated[
        tuple[float | None, float | None] | None, BeforeValidator(_principal_point)
    ] = None
    """(cx, cy) tau is measured from, pixels, when no intrinsics are known
    (``camera.principal_x_px``, ``principal_y_px``); a None component (or None) = the image centre
    along that axis."""
    undistort: bool = False
    """Undistort feature positions with the intrinsics' distortion before tau."""


@config_section(prefix="sim")
class SimConfig:
    """Simulator options of a run."""

    physics_hz: Annotated[float, Field(gt=0.0)] = 100.0
    """Maximum physics step rate."""
    time_limit_s: Annotated[float, Field(ge=0.0)] = 0.0
    """Episode time limit; 0 = the world's own."""
    skip_unused_frames: bool = True
    """Render and track only the frames the controller can use
    (:meth:`~taunav.control.SpaController.needs_frame`): in Sense-Perceive-Act mode the act phase's
    frames but its last are physics only. The controller then sees exactly the flow it would
    otherwise pool, except that the tracker starts afresh at each sense phase instead of carrying
    its tracks through the act phase. With a video every frame is still rendered, but only these
    are tracked, so the run is the same with or without camera.mp4. Ignored in continuous mode."""
    mip_filter: MipFilter = MipFilter.LINEAR_U
    """The renderer's texture filter (:class:`~taunav.sim.camera.MipFilter`): the default
    ``linear-u`` blends two mip levels along the surface; ``nearest`` fetches one (a little softer,
    never aliasing) and renders about a third faster, for long sweeps where that matters more than
    texture fidelity."""


@config_section()
class RunConfig:
    """Everything that configures a closed-loop run; dotted keys are the ``--set`` keys.

    ``camera.*``, ``robot.*`` (``robot.speed_mps`` is the cruising speed the controller
    commands), ``spa.*`` are the contract keys of DESIGN.md section 7.
    """

    camera: CameraConfig = field(default_factory=CameraConfig)
    """Camera model and mounting."""
    robot: RobotConfig = field(default_factory=RobotConfig)
    """Kinematic model, limits and cruising speed."""
    sim: SimConfig = field(default_factory=SimConfig)
    """Physics rate and time limit."""
    sensor: SensorConfig = field(default_factory=SensorConfig)
    """Camera sensor realism: a profile (``ideal``, ``indoor``, ``dim``) and overrides of its
    numbers (shading, vignetting, motion blur, gain, noise, gamma, dropped frames); lens distortion
    is ``camera.k1``, ``camera.k2``."""
    perception: TrackerConfig = field(default_factory=TrackerConfig)
    """Feature tracker."""
    tau: TauFilterConfig = field(default_factory=TauFilterConfig)
    """Region filtering (trim, minimum count, early trim)."""
    layout: LayoutPreset = LayoutPreset.REFERENCE
    """Region layout preset."""
    spa: SpaConfig = field(default_factory=SpaConfig)
    """Sense-Perceive-Act timing."""
    laws: LawsConfig = field(default_factory=LawsConfig)
    """Motion primitive gains."""
    scene: SceneConfig = field(default_factory=SceneConfig)
    """Scene classification thresholds."""
    safety: SafetyConfig = field(default_factory=SafetyConfig)
    """Lost-perception handling."""
    obstacle: ObstacleConfig = field(default_factory=ObstacleConfig)
    """Obstacle avoidance manoeuvre."""
    recovery: RecoveryConfig = field(default_factory=RecoveryConfig)
    """Leaving a stop (creep, back off, turn), phantom centre taus, blocked."""
    movers: MoversConfig = field(default_factory=MoversConfig)
    """Yielding to an object that moves into the path."""

    def controller(self) -> ControllerConfig:
        """The controller's part of the configuration."""
        return ControllerConfig(
            spa=self.spa,
            laws=self.laws,
            scene=self.scene,
            safety=self.safety,
            obstacle=self.obstacle,
            recovery=self.recovery,
            movers=self.movers,
            camera_hfov_deg=self.camera.hfov_deg,
        )

    def pipeline(self, *, undistort: bool = False) -> PipelineConfig:
        """The navigation pipeline's part (principal point: ``camera.principal_*_px``)."""
        return PipelineConfig(
            perception=self.perception,
            tau=self.tau,
            layout=self.layout,
            controller=self.controller(),
            speed_mps=self.robot.speed_mps,
            principal_point_px=(self.camera.principal_x_px, self.camera.principal_y_px),
            undistort=undistort,
        )


def run_config(overrides: Mapping[str, Any] | None = None) -> RunConfig:
    """The default :class:`RunConfig` with ``overrides`` (dotted keys or sections) applied."""
    return apply_overrides(RunConfig(), overrides or {})
