"""The configuration layer: every section of a run, validated, and the YAML / ``--set`` layer.

The bottom of the package (beside :mod:`taunav.types` and :mod:`taunav.errors`): perception,
control, the simulator, the pipeline, the ROS nodes and the commands all read their settings
from here, and a robot-side node that imports its configuration loads nothing of the simulator.

- :mod:`taunav.config.camera`: ``camera.*``; :mod:`taunav.config.robot`: ``robot.*``;
  :mod:`taunav.config.perception`: ``perception.*``, ``tau.*``, ``layout``;
  :mod:`taunav.config.control`: ``spa.*``, ``laws.*``, ``scene.*``, ``safety.*``, ``obstacle.*``;
  :mod:`taunav.config.sensor`: ``sensor.*``; :mod:`taunav.config.run`: ``sim.*``, the whole
  :class:`RunConfig` and the pipeline's part.
- :mod:`taunav.config.overrides`: dotted keys, coercion, ``--config`` files and ``--set``
  options, with "did you mean" for unknown keys.
- :mod:`taunav.config.section`: what makes every section a frozen, strict pydantic dataclass
  (:func:`~taunav.config.section.config_section`), its ConfigError messages, and the schema
  (ranges, descriptions) that docs/config.md and the ROS parameters are generated from.
"""

from __future__ import annotations

from taunav.config.camera import CameraConfig, CameraPreset
from taunav.config.control import (
    ControllerConfig,
    LawsConfig,
    MoversConfig,
    ObstacleConfig,
    ObstacleOffset,
    SafetyConfig,
    SceneConfig,
    SingleWallSetpoint,
    SpaConfig,
    at_speed,
)
from taunav.config.overrides import (
    apply_overrides,
    config_keys,
    config_to_dict,
    load_overrides_file,
    parse_set_options,
)
from taunav.config.perception import (
    Detector,
    FbCheck,
    FeaturePosition,
    LayoutPreset,
    LkParams,
    TauFilterConfig,
    TrackerConfig,
    TrackerMode,
)
from taunav.config.robot import RobotConfig, RobotModel
from taunav.config.run import (
    DEFAULT_SPEED_MPS,
    MipFilter,
    PipelineConfig,
    RunConfig,
    SimConfig,
    run_config,
)
from taunav.config.sensor import SensorConfig, SensorEffects, SensorProfile

__all__ = [
    "DEFAULT_SPEED_MPS",
    "CameraConfig",
    "CameraPreset",
    "ControllerConfig",
    "Detector",
    "FbCheck",
    "FeaturePosition",
    "LawsConfig",
    "LayoutPreset",
    "LkParams",
    "MipFilter",
    "MoversConfig",
    "ObstacleConfig",
    "ObstacleOffset",
    "PipelineConfig",
    "RobotConfig",
    "RobotModel",
    "RunConfig",
    "SafetyConfig",
    "SceneConfig",
    "SensorConfig",
    "SensorEffects",
    "SensorProfile",
    "SimConfig",
    "SingleWallSetpoint",
    "SpaConfig",
    "TauFilterConfig",
    "TrackerConfig",
    "TrackerMode",
    "apply_overrides",
    "at_speed",
    "config_keys",
    "config_to_dict",
    "load_overrides_file",
    "parse_set_options",
    "run_config",
]
