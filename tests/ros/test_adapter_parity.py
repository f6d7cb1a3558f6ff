"""ROS 1 and ROS 2 take the same parameters: names, defaults, descriptions; old names warn.

Both adapters declare every parameter from one set of tables (taunav.ros.params for the
configuration keys, taunav.ros.options for the adapters' and the simulator's options); these
tests fail if either adapter adds, drops or re-spells one, in the code or in the parameter files
users load (ros1/.../defaults.yaml, ros2/.../taunav.yaml). Nothing here needs a middleware.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from taunav.errors import ConfigError
from taunav.ros.options import DEPRECATED_NAMES, renamed
from taunav.ros.ros1 import parameters as ros1
from taunav.ros.ros1.runtime import CORE_NAMES, NODE_NAMES, Node
from taunav.ros.ros2 import parameters as ros2

ROOT = Path(__file__).resolve().parents[2]
ROS1_FILE = ROOT / "ros1" / "taunav_ros1" / "config" / "defaults.yaml"
ROS2_FILE = ROOT / "ros2" / "taunav_ros" / "config" / "taunav.yaml"

#: ROS 1 node -> the ROS 2 node of the same role (its default name).
PAIRS: dict[Node, str] = {**CORE_NAMES, Node.SIM: ros2.SIM_NODE_NAME}


def _leaves(tree: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            out.update(_leaves(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


@pytest.mark.parametrize("node", list(PAIRS), ids=lambda n: n.value)
def test_both_adapters_declare_the_same_names_defaults_and_descriptions(node: Node) -> None:
    one = {s.name: (s.default, s.type, s.choices, s.description) for s in ros1.node_specs(node)}
    two = {
        s.name: (s.default, s.type, s.choices, s.description) for s in ros2.node_specs(PAIRS[node])
    }
    assert one == two
    # The adapter options are one dotted section in both: ros.tick_hz (ROS 1 ~ros/tick_hz).
    options = {name for name in one if name.startswith("ros.")}
    assert all(ros1.param_name(n) == "~ros/" + n.removeprefix("ros.") for n in options)


def test_the_controller_and_combined_nodes_take_every_adapter_option_they_use() -> None:
    # Pinned: what each node reads (docs/ros2.md's table), the same for both middlewares.
    def options(node: Node) -> list[str]:
        return sorted(s.name for s in ros1.node_specs(node) if s.name.startswith("ros."))

    assert options(Node.FLOW) == ["ros.image_transport"]
    assert options(Node.TAU) == ["ros.use_camera_info", "ros.yaw_rate_source"]
    assert options(Node.CONTROLLER) == ["ros.cmd_vel_stamped", "ros.tick_hz", "ros.use_camera_info"]
    assert options(Node.COMBINED) == [
        "ros.cmd_vel_stamped", "ros.image_transport", "ros.publish_debug_image",
        "ros.publish_flow", "ros.publish_taus", "ros.tick_hz", "ros.use_camera_info",
        "ros.yaw_rate_source",
    ]  # fmt: skip


@pytest.mark.parametrize("node", list(PAIRS), ids=lambda n: n.value)
def test_the_parameter_files_hold_the_same_keys_and_values(node: Node) -> None:
    # Each file spells out every default (unset optional keys: ROS 1 a comment, ROS 2 left
    # out); read back, the two sections of a node are the same mapping.
    first = yaml.safe_load(ROS1_FILE.read_text(encoding="utf-8"))[NODE_NAMES[node]]
    second = yaml.safe_load(ROS2_FILE.read_text(encoding="utf-8"))
    section = second[f"/**/{PAIRS[node]}"]["ros__parameters"]
    assert _leaves(first) == _leaves(section)
    # And they are all of the node's parameters with a default.
    expected = {s.name for s in ros1.node_specs(node) if s.default is not None}
    assert set(_leaves(first)) == expected


class _Rospy:
    """The part of rospy PrivateParameters uses: a private namespace and a warning log."""

    def __init__(self, private: dict[str, Any]) -> None:
        self.private = private
        self.warnings: list[str] = []

    def get_param(self, name: str, default: Any) -> Any:
        assert name == "~"
        return self.private or default

    def logwarn(self, line: str) -> None:
        self.warnings.append(line)


def test_old_ros1_spellings_still_work_for_a_release_with_a_warning_naming_the_new_key() -> None:
    rospy = _Rospy({"tick_hz": 5.0, "spa": {"alpha_s": 0.4}})
    params, options = ros1.core_parameters(rospy, Node.CONTROLLER)
    assert options.tick_hz == 5.0
    assert params.config == {"spa.alpha_s": 0.4}
    assert rospy.warnings == [
        "parameter ~tick_hz is deprecated and goes in the next release: use ~ros/tick_hz"
    ]
    # Both given: the new key's value, and the old one is named as ignored.
    both = _Rospy({"image_transport": "compressed", "ros": {"image_transport": "raw"}})
    _, options = ros1.core_parameters(both, Node.FLOW)
    assert options.image_transport.value == "raw"
    assert both.warnings == [
        "parameter ~image_transport ignored: ~ros/image_transport replaces it and is set"
    ]
    # An old name of an option the node does not take stays unknown.
    with pytest.raises(ConfigError, match=r"unknown parameter ~tick_hz"):
        ros1.core_parameters(_Rospy({"tick_hz": 5.0}), Node.FLOW)
    # The new spelling: no warning.
    quiet = _Rospy({"ros": {"tick_hz": 20.0}})
    _, options = ros1.core_parameters(quiet, Node.COMBINED)
    assert (options.tick_hz, quiet.warnings) == (20.0, [])


def test_the_deprecated_names_are_the_old_ros1_options_only() -> None:
    assert dict(DEPRECATED_NAMES) == {
        "tick_hz": "ros.tick_hz",
        "image_transport": "ros.image_transport",
    }
    values, warnings = renamed({"layout": "strips"}, known={"layout", "ros.tick_hz"})
    assert (values, warnings) == ({"layout": "strips"}, [])
