"""Private parameters of the ROS 1 nodes: names, the values given, validation, the defaults file.

Every parameter has the dotted name it has in ROS 2 (a configuration key such as
``spa.alpha_s``, an adapter option ``ros.tick_hz``, a simulator option ``world``), written
with ``/`` for ``.`` under the node's private namespace (:func:`param_name`: ``~spa/alpha_s``,
``~ros/tick_hz``; on the command line ``_spa/alpha_s:=0.4``). :func:`node_specs` lists them per
node, from the same tables as the ROS 2 adapter's (:mod:`taunav.ros.params`,
:mod:`taunav.ros.options`). :class:`PrivateParameters` reads what is set, refuses unknown names
with a "did you mean", and takes the deprecated spellings (``~tick_hz``) with a warning naming
the new key; every node writes the values it uses back (``rosparam get /taunav_controller``
shows the configuration in force). :func:`defaults_yaml` writes
``ros1/taunav_ros1/config/defaults.yaml``.
"""

from __future__ import annotations

import enum
from typing import TYPE_CHECKING, Any, Final

import yaml

from taunav.errors import ConfigError, did_you_mean
from taunav.ros.core import NODE_PARAMETERS, apply_parameters, parameter_values
from taunav.ros.nodes.maps import maps_specs
from taunav.ros.options import (
    SIM_OPTIONS,
    AdapterOptions,
    adapter_option_specs,
    apply_adapter_options,
    refusal,
    renamed,
    sim_config_specs,
)
from taunav.ros.ros1.runtime import CORE_NAMES, NODE_NAMES, Node

if TYPE_CHECKING:
    from collections.abc import Callable, Collection, Mapping, Sequence

    from taunav.ros.params import ParamSpec

__all__ = [
    "PrivateParameters",
    "configured_core",
    "core_parameters",
    "defaults_yaml",
    "flatten",
    "node_specs",
    "param_name",
    "param_value",
]


def param_name(key: str) -> str:
    """The private ROS 1 parameter of a dotted key: ``spa.alpha_s`` -> ``~spa/alpha_s``."""
    return "~" + key.replace(".", "/")


def param_value(value: object) -> Any:
    """A configuration value as an XML-RPC parameter value (Enum -> value, tuple -> list).

    Returns None for a value the parameter server cannot hold (None itself).
    """
    if isinstance(value, enum.Enum):
        return param_value(value.value)
    if isinstance(value, (tuple, list)):
        return [param_value(v) for v in value]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return str(value)


def flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A nested parameter tree as dotted keys: ``{"spa": {"alpha_s": 1}}`` -> ``spa.alpha_s``."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            flat.update(flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def node_specs(node: Node) -> tuple[ParamSpec, ...]:
    """Every private parameter of a node, named by its dotted key (the ROS 2 node's names).

    Robot-side nodes: their core's parameters, then their adapter options (``ros.*``); the
    simulator: its options, then the run-configuration keys it reads; the maps node:
    ``maps.*``, ``layout``, ``tau.*`` (:func:`~taunav.ros.nodes.maps.maps_specs`).
    """
    if node is Node.SIM:
        return (*SIM_OPTIONS.values(), *sim_config_specs())
    if node is Node.MAPS:
        return maps_specs()
    core = CORE_NAMES[node]
    return (*NODE_PARAMETERS[core], *adapter_option_specs(core))


class PrivateParameters:
    """The private parameters of a node, checked against the names it knows.

    Args:
        rospy: The rospy module (after init_node).
        options: The node's own options (adapter options ``ros.*``, or the simulator's).
        keys: The dotted configuration keys of the node's core (or of the sim's RunConfig).
        warn: Where a deprecated name is reported; default ``rospy.logwarn``.

    Raises:
        ConfigError: For a private parameter the node does not know (with a "did you mean").
    """

    def __init__(
        self,
        rospy: Any,
        *,
        options: Sequence[ParamSpec],
        keys: Collection[str],
        warn: Callable[[str], None] | None = None,
    ) -> None:
        self._rospy = rospy
        tree = rospy.get_param("~", {})
        given = flatten(tree) if isinstance(tree, dict) else {}
        known = sorted({*(spec.name for spec in options), *keys})
        given, warnings = renamed(given, known=known, spell=param_name)
        for line in warnings:
            (warn or rospy.logwarn)(line)
        for key in sorted(given):
            if key not in known:
                hint = did_you_mean(param_name(key), [param_name(k) for k in known])
                msg = f"unknown parameter {param_name(key)}{hint}"
                raise ConfigError(msg)
        self.options = {spec.name: given.get(spec.name, spec.default) for spec in options}
        self.config = {key: value for key, value in given.items() if key in keys}

    def publish(self, values: Mapping[str, Any]) -> None:
        """Write values in use to the private namespace, so ``rosparam get`` shows them."""
        for key, value in values.items():
            wire = param_value(value)
            if wire is not None:
                self._rospy.set_param(param_name(key), wire)


def core_parameters(rospy: Any, node: Node) -> tuple[PrivateParameters, AdapterOptions]:
    """A robot-side node's private parameters, and its adapter options validated.

    Raises:
        ConfigError: For an unknown parameter or an option value refused (naming it).
    """
    core = CORE_NAMES[node]
    keys = {spec.name for spec in NODE_PARAMETERS[core]}
    params = PrivateParameters(rospy, options=adapter_option_specs(core), keys=keys)
    return params, apply_adapter_options(AdapterOptions(), params.options, spell=param_name)


def configured_core(params: PrivateParameters, core: Any) -> Any:
    """``core`` with the node's private parameters applied, and the values in use published.

    Raises:
        ConfigError: Naming the parameter (as ``~spa/alpha_s``), its value and the reason.
    """
    try:
        configured = apply_parameters(core, params.config)
    except ConfigError as exc:
        text = refusal(lambda v: apply_parameters(core, v), params.config, exc, spell=param_name)
        raise ConfigError(text) from None
    params.publish(params.options)
    params.publish(parameter_values(configured))
    return configured


# -- defaults file -------------------------------------------------------------------------

_DEFAULTS_HEADER: Final = """\
# Private parameters of the taunav ROS 1 nodes, with their defaults (the launch file loads this;
# copy it, edit, and pass config:=your.yaml). Keys are the ROS 2 nodes' parameter names with "/"
# for "." (spa.alpha_s -> spa/alpha_s, ros.tick_hz -> ros/tick_hz); a commented key is unset by
# default (the mode's default).
# Generated from the code: python -m taunav.ros.ros1.nodes --defaults (a test checks they agree).
"""


def _yaml_scalar(value: object) -> str:
    # A one-element flow list dumps any scalar or list the way YAML reads it back.
    return str(yaml.safe_dump([param_value(value)], default_flow_style=True, width=1000))[1:-2]


def _emit(lines: list[str], entries: Sequence[tuple[str, object, str]]) -> None:
    """Nested YAML (two-space indent under the node) with each description as a comment."""
    opened: list[str] = []
    for key, value, description in entries:
        *sections, leaf = key.split(".")
        common = 0
        while common < min(len(opened), len(sections)) and opened[common] == sections[common]:
            common += 1
        opened = opened[:common]
        for section in sections[common:]:
            lines.append(f"{'  ' * (len(opened) + 1)}{section}:")
            opened.append(section)
        indent = "  " * (len(sections) + 1)
        comment = f"  # {description}" if description else ""
        if value is None:
            lines.append(f"{indent}# {leaf}:{comment}")
        else:
            lines.append(f"{indent}{leaf}: {_yaml_scalar(value)}{comment}")


def defaults_yaml() -> str:
    """The text of ``ros1/taunav_ros1/config/defaults.yaml``: every node's private parameters.

    One top-level section per node (its rospy name), as ``rosparam load`` expects; inside, its
    parameters (:func:`node_specs`) nested by key, sorted (the simulator: its options first).
    """
    lines = [_DEFAULTS_HEADER.rstrip("\n")]
    for node in CORE_NAMES:
        lines.append(f"{NODE_NAMES[node]}:")
        entries = [(spec.name, spec.default, spec.description) for spec in node_specs(node)]
        _emit(lines, sorted(entries, key=lambda e: e[0]))
    lines.append(f"{NODE_NAMES[Node.SIM]}:")
    sim = [(spec.name, spec.default, spec.description) for spec in SIM_OPTIONS.values()]
    config = sorted(sim_config_specs(), key=lambda spec: spec.name)
    sim += [(spec.name, spec.default, spec.description) for spec in config]
    _emit(lines, sim)
    lines.append(f"{NODE_NAMES[Node.MAPS]}:")
    maps = [(spec.name, spec.default, spec.description) for spec in maps_specs()]
    _emit(lines, sorted(maps, key=lambda e: e[0]))
    return "\n".join(lines) + "\n"
