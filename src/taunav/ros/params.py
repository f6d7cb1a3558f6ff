"""ROS parameters of the node cores, derived from the configuration dataclasses.

Every tunable of a node is a dotted configuration key, the same key ``taunav run --set`` takes
(``spa.alpha_s``, ``perception.max_features``, ``robot.speed_mps``, ...), plus two node options
(:class:`NodeOptions`, keys ``node.*``). :data:`NODE_PARAMETERS` lists them per node as
:class:`ParamSpec` (name, default, description and range from the configuration's schema,
:mod:`taunav.config.section`, ROS type); both
adapters declare exactly these (ROS 2 keeps the dots; ROS 1 puts them under the private
namespace). :func:`apply_parameters` validates a change by building the new configuration with
:func:`taunav.config.apply_overrides` and reconfigures the core only if it is valid; otherwise it
raises :class:`~taunav.errors.ConfigError` with the reason and the core keeps its old values.

Optional keys (``perception.lk_window_px`` and the like) have the default None: "not set, use
the mode's default" (ROS 2: a parameter declared with a type and no value).
"""

from __future__ import annotations

import dataclasses
import enum
import inspect
import re
import types
import typing
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Annotated, Any, Final, Protocol

from pydantic import Field

from taunav.config import RunConfig, apply_overrides, config_keys
from taunav.config.section import config_section, field_description, field_range, is_section
from taunav.errors import ConfigError, did_you_mean

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping

__all__ = [
    "NODE_NAMES",
    "NODE_PARAMETERS",
    "NodeOptions",
    "ParamSpec",
    "ParamType",
    "apply_parameters",
    "config_specs",
    "option_table",
    "parameter_values",
]


@config_section()
class NodeOptions:
    """Options of the ROS nodes that are not part of a run's configuration (keys ``node.*``)."""

    undistort: bool = False
    """Undistort feature positions with the camera's distortion coefficients (CameraInfo ``d`` or
    the calibration YAML) before tau (tau_computation, combined)."""
    yaw_rate_max_age_s: Annotated[float, Field(gt=0.0)] = 0.2
    """With perception.derotation = imu, the oldest yaw-rate sample a frame may use, seconds after
    the sample's stamp: a frame whose interval holds no sample takes the latest one (an odometry
    slower than the camera) if it is at most this old; otherwise, or before any, the frame is used
    without derotation and the node warns (tau_computation, combined)."""


class ParamType(enum.Enum):
    """Type of a parameter; ``.value`` is the rclpy ``Parameter.Type`` name in lower case."""

    BOOL = "bool"
    INTEGER = "integer"
    DOUBLE = "double"
    STRING = "string"
    BOOL_ARRAY = "bool_array"
    INTEGER_ARRAY = "integer_array"
    DOUBLE_ARRAY = "double_array"
    STRING_ARRAY = "string_array"


ParamValue = bool | int | float | str | tuple[bool | int | float | str, ...] | None


@dataclass(frozen=True)
class ParamSpec:
    """One ROS parameter of a node.

    Attributes:
        name: Dotted configuration key, e.g. ``spa.alpha_s``.
        default: Default value in its ROS form: enums by value (a string), tuples of scalars,
            None for an optional key that is not set.
        description: What it is, with units and range (from the configuration's schema).
        type: ROS parameter type.
        choices: Allowed strings of an enum-valued parameter (empty otherwise).
    """

    name: str
    default: ParamValue
    description: str
    type: ParamType
    choices: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.name or " " in self.name:
            msg = f"ParamSpec.name: expected a dotted key without spaces, got {self.name!r}"
            raise ConfigError(msg)
        given: object = self.type
        if not isinstance(given, ParamType):
            msg = f"ParamSpec.type: expected a ParamType, got {given!r}"
            raise ConfigError(msg)


#: Names of the node cores, the keys of :data:`NODE_PARAMETERS`.
NODE_NAMES: Final = ("optical_flow", "tau_computation", "controller", "combined")

_PERCEPTION: Final = ("perception",)
_TAU: Final = ("tau", "layout", "node.undistort", "node.yaw_rate_max_age_s")
_CONTROL: Final = (
    "spa",
    "laws",
    "scene",
    "safety",
    "obstacle",
    "recovery",
    "movers",
    "robot.speed_mps",
)

# Leaf keys of those sections a node leaves out (it has no use for them).
_NODE_EXCLUDED: Final = MappingProxyType({"optical_flow": ("perception.derotation",)})

# Configuration keys (sections or leaves) each node exposes.
_NODE_KEYS: Final = MappingProxyType(
    {
        "optical_flow": _PERCEPTION,
        # Derotation happens in the Tau stage: the tau node's key, not the flow node's.
        "tau_computation": ("perception.derotation", *_TAU),
        # The controller pools the Tau node's samples: it needs the same tau.* and layout.
        "controller": (*_CONTROL, "tau", "layout"),
        "combined": (*_PERCEPTION, *_TAU, *_CONTROL),
    }
)


@dataclass(frozen=True)
class _Root:
    """The two configuration trees parameters address: a RunConfig and the NodeOptions."""

    run: RunConfig = dataclasses.field(default_factory=RunConfig)
    node: NodeOptions = dataclasses.field(default_factory=NodeOptions)


def _leaf(config: object, key: str) -> tuple[Any, Any, type]:
    """(value, type hint, owning class) of a dotted leaf key."""
    parts = key.split(".")
    owner: Any = config
    for part in parts[:-1]:
        owner = getattr(owner, part)
    hint = typing.get_type_hints(type(owner))[parts[-1]]
    return getattr(owner, parts[-1]), hint, type(owner)


def _attribute_docs(cls: type) -> dict[str, str]:
    """``name: text`` entries of the Attributes section of a Google-style docstring."""
    doc = inspect.getdoc(cls) or ""
    match = re.search(r"^Attributes:\n(.*?)(?:\n\S|\Z)", doc, flags=re.MULTILINE | re.DOTALL)
    if match is None:
        return {}
    entries: dict[str, str] = {}
    current = None
    for line in match.group(1).splitlines():
        head = re.match(r"^    (\w+): (.*)$", line)
        if head is not None:
            current = head.group(1)
            entries[current] = head.group(2).strip()
        elif current is not None and line.strip():
            entries[current] += " " + line.strip()
    return {name: _plain(text) for name, text in entries.items()}


def _schema_description(cls: type, name: str) -> str | None:
    """A section field's description with its range (``... Range: (0, 60].``); None if none."""
    if not is_section(cls):
        return None
    text = " ".join(field_description(cls, name).split())
    if not text:
        return None
    rng = field_range(cls, name)
    return _plain(f"{text} Range: {rng}." if rng else text)


def _plain(text: str) -> str:
    """Docstring markup out: ``x`` -> x, :class:`~a.B` -> B."""
    text = re.sub(r":\w+:`~?(?:[\w.]*\.)?([\w]+)`", r"\1", text)
    return text.replace("``", "")


_SCALARS: Final = MappingProxyType(
    {bool: ParamType.BOOL, int: ParamType.INTEGER, float: ParamType.DOUBLE, str: ParamType.STRING}
)
_ARRAYS: Final = MappingProxyType(
    {
        ParamType.BOOL: ParamType.BOOL_ARRAY,
        ParamType.INTEGER: ParamType.INTEGER_ARRAY,
        ParamType.DOUBLE: ParamType.DOUBLE_ARRAY,
        ParamType.STRING: ParamType.STRING_ARRAY,
    }
)


def _scalar_type(key: str, hint: Any) -> tuple[ParamType, tuple[str, ...]]:
    if isinstance(hint, type) and issubclass(hint, enum.Enum):
        return ParamType.STRING, tuple(str(m.value) for m in hint)
    if hint in _SCALARS:
        return _SCALARS[hint], ()
    msg = f"{key}: a field of type {hint!r} cannot be a ROS parameter"
    raise ConfigError(msg)


def _param_type(key: str, hint: Any) -> tuple[ParamType, tuple[str, ...]]:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        options = [a for a in typing.get_args(hint) if a is not type(None)]
        if len(options) == 1:
            return _param_type(key, options[0])
    if origin is tuple:
        args = {a for a in typing.get_args(hint) if a is not Ellipsis}
        if len(args) == 1:
            scalar, choices = _scalar_type(key, args.pop())
            return _ARRAYS[scalar], choices
    return _scalar_type(key, hint)


def _ros_value(value: Any, kind: ParamType) -> ParamValue:
    if value is None:
        return None
    if isinstance(value, enum.Enum):
        return str(value.value)
    if isinstance(value, tuple):
        return tuple(str(v.value) if isinstance(v, enum.Enum) else v for v in value)
    if kind is ParamType.DOUBLE:
        return float(value)
    return typing.cast("ParamValue", value)


def _spec(root: _Root, key: str) -> ParamSpec:
    tree: object = root.node if key.startswith("node.") else root.run
    local = key.removeprefix("node.")
    value, hint, owner = _leaf(tree, local)
    kind, choices = _param_type(key, hint)
    name = local.rsplit(".", 1)[-1]
    description = _schema_description(owner, name) or _attribute_docs(owner).get(name, key)
    return ParamSpec(key, _ros_value(value, kind), description, kind, choices)


def _expand(root: _Root, key: str) -> list[str]:
    if key.startswith("node."):
        return [key]
    section = getattr(root.run, key.split(".", 1)[0])
    if "." not in key and dataclasses.is_dataclass(section):
        return config_keys(section, prefix=f"{key}.")
    return [key]


def _build_parameters() -> Mapping[str, tuple[ParamSpec, ...]]:
    root = _Root()
    table = {}
    for node, keys in _NODE_KEYS.items():
        skip = set(_NODE_EXCLUDED.get(node, ()))
        names = [name for key in keys for name in _expand(root, key) if name not in skip]
        table[node] = tuple(_spec(root, name) for name in names)
    return MappingProxyType(table)


#: node name -> its parameters (ParamSpec), in a stable order.
NODE_PARAMETERS: Final = _build_parameters()


def config_specs(keys: Iterable[str], *, exclude: Iterable[str] = ()) -> tuple[ParamSpec, ...]:
    """The parameters of run-configuration keys; a section name stands for all its keys.

    Args:
        keys: Dotted keys or sections of :class:`RunConfig` (``camera``, ``sim.time_limit_s``).
        exclude: Leaf keys of those sections to leave out (ones no ROS parameter can hold).

    Returns:
        One ParamSpec per leaf key, in the order given (a section's keys in field order).

    Raises:
        ConfigError: For a key that is not in the run configuration, or a leaf that cannot be
            a ROS parameter.
    """
    root = _Root()
    skip = set(exclude)
    names = [name for key in keys for name in _expand(root, key) if name not in skip]
    return tuple(_spec(root, name) for name in names)


def option_table(options: type) -> tuple[ParamSpec, ...]:
    """The parameters of a flat options dataclass: one per field, named by the field.

    Defaults, types and choices come from the fields, descriptions from the class's Attributes
    docstring; this is how both adapters declare their own options from one definition.

    Args:
        options: A frozen dataclass whose fields all have defaults.

    Returns:
        One ParamSpec per field, in field order.

    Raises:
        ConfigError: For a field that cannot be a ROS parameter.
    """
    default = options()
    docs = _attribute_docs(options)
    specs = []
    for field in dataclasses.fields(default):
        value, hint, _ = _leaf(default, field.name)
        kind, choices = _param_type(field.name, hint)
        description = _schema_description(options, field.name) or docs.get(field.name, field.name)
        specs.append(ParamSpec(field.name, _ros_value(value, kind), description, kind, choices))
    return tuple(specs)


class _Configurable(Protocol):
    """What :func:`apply_parameters` needs of a node core."""

    node_name: str

    @property
    def run_config(self) -> RunConfig:
        """The configuration in use."""

    @property
    def options(self) -> NodeOptions:
        """The node options in use."""

    def reconfigure(self, run_config: RunConfig, options: NodeOptions) -> None:
        """Switch to a validated configuration (raises ConfigError and keeps the old one)."""


CoreT = typing.TypeVar("CoreT", bound=_Configurable)


def _node_specs(core: _Configurable) -> dict[str, ParamSpec]:
    name = getattr(core, "node_name", None)
    if not isinstance(name, str) or name not in NODE_PARAMETERS:
        msg = f"apply_parameters: expected a node core ({', '.join(NODE_NAMES)}), got {core!r}"
        raise ConfigError(msg)
    return {spec.name: spec for spec in NODE_PARAMETERS[name]}


def apply_parameters(core: CoreT, values: Mapping[str, Any]) -> CoreT:
    """Change parameters of a node core, all or none.

    Args:
        core: An OpticalFlowCore, TauCore, ControllerCore or CombinedCore.
        values: Parameter name (a key of the node's :data:`NODE_PARAMETERS`) -> new value in its
            ROS form (enum by value, arrays as lists, None to unset an optional key).

    Returns:
        ``core``, reconfigured (its cycle restarts where the change requires it: a new tracker
        forgets its tracks, a new controller starts a fresh sense phase).

    Raises:
        ConfigError: Naming the parameter and the reason, for an unknown name or a value the
            configuration rejects; ``core`` is unchanged then.
    """
    specs = _node_specs(core)
    run_changes: dict[str, Any] = {}
    node_changes: dict[str, Any] = {}
    for name, value in values.items():
        if name not in specs:
            msg = f"unknown parameter '{name}' of node {core.node_name}{did_you_mean(name, specs)}"
            raise ConfigError(msg)
        spec = specs[name]
        if spec.choices and value is not None:
            items = list(value) if isinstance(value, (list, tuple)) else [value]
            bad = [v for v in items if str(v).lower() not in {c.lower() for c in spec.choices}]
            if bad:
                msg = f"{name}: expected one of {', '.join(spec.choices)}, got {bad[0]!r}"
                raise ConfigError(msg)
        clean = tuple(value) if isinstance(value, list) else value
        if name.startswith("node."):
            node_changes[name.removeprefix("node.")] = clean
        else:
            run_changes[name] = clean
    run_config = apply_overrides(core.run_config, run_changes)
    options = apply_overrides(core.options, node_changes)
    core.reconfigure(run_config, options)
    return core


def parameter_values(core: _Configurable) -> dict[str, ParamValue]:
    """The current value of every parameter of ``core``, in its ROS form (see ParamSpec)."""
    specs = _node_specs(core)
    values: dict[str, ParamValue] = {}
    for name, spec in specs.items():
        tree: object = core.options if name.startswith("node.") else core.run_config
        value, _, _ = _leaf(tree, name.removeprefix("node."))
        values[name] = _ros_value(value, spec.type)
    return values
