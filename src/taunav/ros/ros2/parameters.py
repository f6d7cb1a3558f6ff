"""ROS 2 parameters of the taunav nodes: declared from the cores' specs, validated on change.

Each node declares the parameters of its core (:data:`taunav.ros.params.NODE_PARAMETERS`,
dotted configuration keys such as ``spa.alpha_s``) and the adapter's own options
(:class:`~taunav.ros.options.AdapterOptions`, keys ``ros.*``; the table the ROS 1 adapter reads
too), with their defaults, descriptions and types. The simulator node declares
:class:`~taunav.ros.options.SimOptions` by their own names and its run-configuration keys; the
maps node its ``maps.*`` options, ``layout`` and ``tau.*``
(:func:`~taunav.ros.nodes.maps.maps_specs`).
A change at run time (``ros2 param set``, a parameter service call) goes through one callback
that builds the new configuration (:func:`taunav.ros.params.apply_parameters`,
:func:`apply_options`): an invalid value is rejected with the ConfigError text as the reason and
the old value stays.

Parameter files (``--ros-args --params-file``) may nest the dotted keys (``spa: {alpha_s:
0.3}``); :func:`default_parameters_yaml` writes one with every default.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any, Final

import yaml

from taunav.errors import ConfigError, did_you_mean
from taunav.ros.nodes.maps import maps_specs
from taunav.ros.options import (
    NODE_OPTIONS,
    SIM_OPTIONS,
    START_ONLY,
    AdapterOptions,
    ImageTransport,
    adapter_option_specs,
    apply_adapter_options,
    sim_config_specs,
)
from taunav.ros.params import NODE_NAMES, NODE_PARAMETERS

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping, Sequence

    from taunav.ros.params import ParamSpec
    from taunav.ros.ros2.runtime import Ros2

__all__ = [
    "MAPS_NODE_NAME",
    "OPTION_KEYS",
    "SIM_NODE_NAME",
    "START_ONLY",
    "ImageTransport",
    "Ros2Options",
    "apply_options",
    "changed_values",
    "current_value",
    "declare",
    "default_parameters_yaml",
    "node_specs",
    "option_specs",
    "refuse_undeclared",
    "ros_value",
]


#: Default name of the simulator node (:mod:`taunav.ros.ros2.sim_node`).
SIM_NODE_NAME: Final = "sim"
#: Default name of the maps node (:mod:`taunav.ros.ros2.maps_node`).
MAPS_NODE_NAME: Final = "maps"

#: The adapter's own options; one definition with the ROS 1 adapter's (taunav.ros.options).
Ros2Options = AdapterOptions

#: Which adapter options each node declares (as ``ros.<name>``; the ROS 1 nodes take the same).
OPTION_KEYS: Final = NODE_OPTIONS


def option_specs(node: str) -> tuple[ParamSpec, ...]:
    """The ``ros.*`` parameters of one node (a name of :data:`taunav.ros.params.NODE_NAMES`)."""
    return adapter_option_specs(node)


def node_specs(node: str) -> tuple[ParamSpec, ...]:
    """Every parameter a node declares (its core's, then its ``ros.*`` options).

    ``sim``: the simulator's options and its run-configuration keys; ``maps``: the maps node's.
    """
    if node == SIM_NODE_NAME:
        return (*SIM_OPTIONS.values(), *sim_config_specs())
    if node == MAPS_NODE_NAME:
        return maps_specs()
    return (*NODE_PARAMETERS[node], *option_specs(node))


def apply_options(options: Ros2Options, values: Mapping[str, Any]) -> Ros2Options:
    """``options`` with ``ros.*`` parameter values applied, all or none.

    Raises:
        ConfigError: Naming the parameter, for an unknown one or a value the options reject.
    """
    return apply_adapter_options(options, values)


def ros_value(value: Any) -> Any:
    """A parameter value as rclpy gives it, in the form the configuration layer takes.

    Arrays arrive as ``array.array`` or lists; the configuration wants tuples.
    """
    if isinstance(value, (list, tuple)) or type(value).__name__ == "array":
        return tuple(value)
    return value


def declare(ros: Ros2, node: Any, specs: Iterable[ParamSpec], *, read_only: bool = False) -> None:
    """Declare ``specs`` on an rclpy node (a None default: declared with its type, unset)."""
    parameter_type = ros.parameter.Parameter.Type
    for spec in specs:
        kind = getattr(parameter_type, spec.type.value.upper())
        text = spec.description
        if spec.choices:
            text = f"{text} One of: {', '.join(spec.choices)}."
        descriptor = ros.ParameterDescriptor(
            name=spec.name, type=kind.value, description=text, read_only=read_only
        )
        if spec.choices:
            descriptor.additional_constraints = f"one of: {', '.join(spec.choices)}"
        default = spec.default
        # No value, only a type: the parameter exists and is unset (an optional key).
        value = kind if default is None else default
        if isinstance(value, tuple):
            value = list(value)
        node.declare_parameter(spec.name, value, descriptor)


def refuse_undeclared(node: Any, *, known: Iterable[str]) -> None:
    """Refuse a parameter given to ``node`` (``-p``, a parameter file) that it does not declare.

    rclpy keeps such values without a word; the ROS 1 nodes refuse an unknown private
    parameter, and so do these, so that a typo never passes as a default silently.

    Raises:
        ConfigError: Naming the first unknown parameter, with a "did you mean".
    """
    names = sorted(known)
    given = getattr(node, "_parameter_overrides", {})  # what -p and parameter files set
    for name in sorted(given):
        if node.has_parameter(name) or name.startswith("qos_overrides."):
            continue  # rclpy's own (use_sim_time), or a QoS override of a publisher
        msg = f"unknown parameter {name}{did_you_mean(name, names)}"
        raise ConfigError(msg)


def current_value(ros: Ros2, node: Any, name: str) -> Any:
    """A declared parameter's value in configuration form; None when it is unset."""
    try:
        return ros_value(node.get_parameter(name).value)
    except ros.rclpy.exceptions.ParameterUninitializedException:
        return None


def changed_values(ros: Ros2, node: Any, specs: Sequence[ParamSpec]) -> dict[str, Any]:
    """Declared values of ``specs`` that differ from their defaults (set by overrides, files)."""
    values = {}
    for spec in specs:
        value = current_value(ros, node, spec.name)
        if value is not None and value != spec.default:
            values[spec.name] = value
    return values


def default_parameters_yaml() -> str:
    """A ROS 2 parameter file with every node's parameters at their defaults.

    One section per node (the names of :data:`taunav.ros.params.NODE_NAMES`, then the simulator
    node ``sim`` and the maps node ``maps``), keys nested at their dots; optional keys that are
    unset by default are left out (a comment lists them).
    """
    lines = [
        "# Every parameter of taunav's ROS 2 nodes at its default; a test keeps it in step.",
        "# Regenerate: python -m taunav.ros.ros2.parameters > ros2/taunav_ros/config/taunav.yaml",
        "# Optional keys unset by default (set them to a value to use one) are listed per node.",
    ]
    document: dict[str, Any] = {}
    nodes = {node: node_specs(node) for node in (*NODE_NAMES, SIM_NODE_NAME, MAPS_NODE_NAME)}
    for node, specs in nodes.items():
        tree: dict[str, Any] = {}
        unset = []
        for spec in specs:
            if spec.default is None:
                unset.append(spec.name)
                continue
            parts = spec.name.split(".")
            branch = tree
            for part in parts[:-1]:
                branch = branch.setdefault(part, {})
            value = spec.default
            branch[parts[-1]] = list(value) if isinstance(value, tuple) else value
        # /**/: the node in any namespace.
        document[f"/**/{node}"] = {"ros__parameters": tree}
        if unset:
            lines.append(f"#   {node}: {', '.join(unset)}")
    body = yaml.safe_dump(document, sort_keys=False, default_flow_style=False)
    return "\n".join(lines) + "\n" + body


if __name__ == "__main__":
    sys.stdout.write(default_parameters_yaml())
