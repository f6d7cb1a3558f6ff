"""Node parameters: derived from the configuration, applied all-or-nothing."""

from __future__ import annotations

import dataclasses

import pytest

from taunav import ConfigError
from taunav.config import config_keys
from taunav.config.control import ControllerConfig
from taunav.experiments.episode import RunConfig
from taunav.perception.flow import TrackerMode
from taunav.ros.core import (
    NODE_NAMES,
    NODE_PARAMETERS,
    CombinedCore,
    ControllerCore,
    OpticalFlowCore,
    ParamType,
    TauCore,
    apply_parameters,
    parameter_values,
)


def names(node: str) -> set[str]:
    return {spec.name for spec in NODE_PARAMETERS[node]}


def test_every_node_has_its_sections() -> None:
    assert set(NODE_PARAMETERS) == set(NODE_NAMES)
    # Derotation is the Tau stage's: the tau node's key, not the flow node's.
    perception = set(config_keys(RunConfig().perception, prefix="perception."))
    assert names("optical_flow") == perception - {"perception.derotation"}
    tau = names("tau_computation")
    assert {"tau.trim_fraction", "tau.min_count", "layout", "node.undistort"} <= tau
    assert {"perception.derotation", "node.yaw_rate_max_age_s"} <= tau
    assert not any(n.startswith("perception.") for n in tau - {"perception.derotation"})
    controller = names("controller")
    assert {"spa.alpha_s", "spa.beta_s", "spa.enabled", "robot.speed_mps"} <= controller
    assert {"layout", "tau.min_count", "tau.trim_fraction"} <= controller
    assert not any(n.startswith(("perception.", "node.")) for n in controller)
    combined = names("combined")
    assert names("optical_flow") | {"perception.derotation"} <= combined
    assert "node.yaw_rate_max_age_s" in combined
    assert {"spa.alpha_s", "tau.min_count", "robot.speed_mps", "node.undistort"} <= combined
    # The keys of DESIGN.md section 7 that a node uses are parameters of it.
    assert not any(n.startswith(("camera.", "sim.")) for n in combined)


def test_defaults_and_types_follow_the_dataclasses() -> None:
    specs = {spec.name: spec for spec in NODE_PARAMETERS["combined"]}
    assert specs["spa.alpha_s"].default == 0.4
    assert specs["spa.alpha_s"].type is ParamType.DOUBLE
    assert specs["spa.enabled"].type is ParamType.BOOL
    assert specs["spa.min_frames"].type is ParamType.INTEGER
    assert specs["perception.mode"].type is ParamType.STRING
    assert specs["perception.mode"].default == "tracked"
    assert specs["perception.mode"].choices == ("thesis", "tracked")
    assert specs["perception.max_features"].type is ParamType.INTEGER_ARRAY
    assert specs["perception.max_features"].default == (250, 150, 250)
    assert specs["perception.lk_window_px"].default is None  # optional: not set
    assert specs["perception.lk_window_px"].type is ParamType.INTEGER
    assert specs["robot.speed_mps"].default == 0.5
    # Descriptions come from the Attributes sections, without reST markup.
    assert "Sense phase length" in specs["spa.alpha_s"].description
    assert all("``" not in s.description and ":class:" not in s.description for s in specs.values())
    # A double-typed parameter has a float default even when the dataclass says 1.
    assert all(
        isinstance(s.default, float)
        for s in specs.values()
        if s.type is ParamType.DOUBLE and s.default is not None
    )


@pytest.mark.parametrize("node", NODE_NAMES)
def test_parameter_values_of_fresh_cores_are_the_defaults(node: str) -> None:
    core = {
        "optical_flow": OpticalFlowCore,
        "tau_computation": TauCore,
        "controller": ControllerCore,
        "combined": CombinedCore,
    }[node]()
    defaults = {spec.name: spec.default for spec in NODE_PARAMETERS[node]}
    assert parameter_values(core) == defaults


def test_apply_takes_effect() -> None:
    core = ControllerCore()
    same = apply_parameters(core, {"spa.alpha_s": 0.8, "spa.beta_s": "0.5", "robot.speed_mps": 1})
    assert same is core
    assert core.config.spa.alpha_s == 0.8
    assert core.config.spa.beta_s == 0.5
    assert core.speed_mps == 1.0
    assert parameter_values(core)["spa.alpha_s"] == 0.8
    apply_parameters(core, {"tau.min_count": 3, "obstacle.default_side": "right"})
    assert core.run_config.tau.min_count == 3


def test_apply_enum_and_array_values() -> None:
    core = OpticalFlowCore()
    apply_parameters(core, {"perception.mode": "thesis", "perception.max_features": [100, 50]})
    assert core.config.mode is TrackerMode.THESIS
    assert core.config.max_features == (100, 50)
    apply_parameters(core, {"perception.lk_window_px": 21})
    assert core.config.lk.window_px == 21
    apply_parameters(core, {"perception.lk_window_px": None})
    assert core.config.lk_window_px is None


@pytest.mark.parametrize(
    ("values", "match"),
    [
        ({"spa.alpha_s": -1.0}, "alpha_s"),
        ({"spa.settle_s": 0.5}, "settle_s"),  # must stay below alpha_s (0.4)
        ({"spa.alpah_s": 0.3}, "did you mean 'spa.alpha_s'"),
        ({"perception.mode": "fast"}, "thesis, tracked"),
        ({"robot.speed_mps": 5.0}, "speed_mps"),
        ({"spa.enabled": "maybe"}, "true or false"),
        ({"tau.min_count": 0}, "min_count"),
        ({"spa.min_frames": 2.5}, "integer"),
    ],
)
def test_bad_values_are_refused_and_nothing_changes(values: dict[str, object], match: str) -> None:
    core = ControllerCore() if "perception.mode" not in values else CombinedCore()
    before = (core.run_config, core.options)
    with pytest.raises(ConfigError, match=match):
        apply_parameters(core, {"spa.beta_s": 0.3, **values})  # a valid change rides along
    assert (core.run_config, core.options) == before


def test_unknown_to_this_node() -> None:
    with pytest.raises(ConfigError, match=r"unknown parameter 'spa\.alpha_s' of node optical_flow"):
        apply_parameters(OpticalFlowCore(), {"spa.alpha_s": 0.3})
    with pytest.raises(ConfigError, match="node core"):
        apply_parameters(object(), {})  # type: ignore[type-var]


def test_tau_layout_parameter_replaces_the_layout() -> None:
    core = TauCore()
    assert core.layout.name == "reference"
    apply_parameters(core, {"layout": "strips", "tau.min_count": 3, "node.undistort": True})
    assert core.layout.name == "strips"
    assert core.config.min_count == 3
    assert core.options.undistort


def test_controller_core_takes_a_controller_config() -> None:
    config = dataclasses.replace(
        ControllerConfig(), spa=dataclasses.replace(ControllerConfig().spa, alpha_s=1.0)
    )
    core = ControllerCore(config=config, speed_mps=0.3)
    assert parameter_values(core)["spa.alpha_s"] == 1.0
    assert parameter_values(core)["robot.speed_mps"] == 0.3
    with pytest.raises(ConfigError, match="ControllerConfig"):
        ControllerCore(config=RunConfig())  # type: ignore[arg-type]
