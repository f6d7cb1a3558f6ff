"""The ROS 1 files (catkin packages, launch file, defaults, setup script) agree with the code.

Nothing here needs ROS 1: these run in the main suite too.
"""

from __future__ import annotations

import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest
import yaml

from taunav.ros.core import NODE_PARAMETERS
from taunav.ros.msgdefs import MSG_NAMES, msg_text
from taunav.ros.options import SIM_OPTIONS, SimOnDone
from taunav.ros.ros1 import nodes, runtime

ROOT = Path(__file__).resolve().parents[2]
ROS1 = ROOT / "ros1"
PACKAGE = ROS1 / "taunav_ros1"
DEFAULTS = PACKAGE / "config" / "defaults.yaml"
LAUNCH = PACKAGE / "launch" / "taunav.launch"
SETUP = ROOT / "scripts" / "setup_ros1.sh"


def _lookup(tree: dict[str, Any], dotted: str) -> Any:
    node: Any = tree
    for part in dotted.split("."):
        node = node[part]
    return node


def _leaves(tree: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    leaves: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            leaves.update(_leaves(value, f"{prefix}{key}."))
        else:
            leaves[f"{prefix}{key}"] = value
    return leaves


def test_defaults_file_changes_nothing_it_only_spells_out_the_defaults() -> None:
    # Every value in the file is the code's default (a key the code has since gained may be
    # missing: its node uses the default anyway). Regenerate the file to add new keys:
    # python -m taunav.ros.ros1.nodes --defaults > ros1/taunav_ros1/config/defaults.yaml
    in_file = _leaves(yaml.safe_load(DEFAULTS.read_text(encoding="utf-8")))
    generated = _leaves(yaml.safe_load(nodes.defaults_yaml()))
    unknown = sorted(set(in_file) - set(generated))
    assert not unknown, f"keys the nodes do not know (or whose default is unset): {unknown}"
    differ = {k: (v, generated[k]) for k, v in in_file.items() if v != generated[k]}
    assert not differ, f"(file, code) defaults differ: {differ}"


@pytest.mark.parametrize("node", list(runtime.CORE_NAMES))
def test_defaults_file_values_have_the_parameter_types(node: nodes.Node) -> None:
    section = yaml.safe_load(DEFAULTS.read_text(encoding="utf-8"))[nodes.NODE_NAMES[node]]
    for spec in NODE_PARAMETERS[runtime.CORE_NAMES[node]]:
        try:
            value = _lookup(section, spec.name)
        except KeyError:
            continue  # unset by default (only a comment), or newer than the file
        expected = list(spec.default) if isinstance(spec.default, tuple) else spec.default
        assert value == expected, spec.name
        assert type(value) is type(expected), spec.name  # 1.0 stays a double, 1 an integer


def test_defaults_file_has_the_contract_keys() -> None:
    data = yaml.safe_load(DEFAULTS.read_text(encoding="utf-8"))
    for node in ("taunav_controller", "taunav_combined"):
        for key in ("spa.alpha_s", "spa.beta_s", "spa.enabled", "robot.speed_mps"):
            _lookup(data[node], key)  # DESIGN.md section 7: the keys evaluation sets


def test_defaults_file_sets_the_sim_to_the_design_camera() -> None:
    sim = yaml.safe_load(DEFAULTS.read_text(encoding="utf-8"))["taunav_sim"]
    # DESIGN.md section 5: MYNT EYE S1030, 752 x 480, 122 degrees, 60 Hz.
    assert sim["camera"]["width_px"] == 752
    assert sim["camera"]["height_px"] == 480
    assert sim["camera"]["hfov_deg"] == 122.0
    assert sim["camera"]["rate_hz"] == 60.0
    assert sim["world"] == "corridor"
    assert sim["lockstep"] is False  # real time by default, as Gazebo
    # The simulator's options: the same names and defaults as the ROS 2 node's parameters.
    assert {k: v for k, v in sim.items() if k in SIM_OPTIONS} == {
        name: spec.default for name, spec in SIM_OPTIONS.items()
    }


def test_launch_file_starts_only_scripts_that_exist_and_are_executable() -> None:
    launch = ET.parse(LAUNCH).getroot()
    started = {n.get("name"): n.get("type") for n in launch.iter("node")}
    assert set(started) == set(nodes.NODE_NAMES.values())
    for name, kind in started.items():
        script = PACKAGE / "scripts" / str(kind)
        assert script.is_file(), name
        assert os.access(script, os.X_OK), script
        node = nodes.Node(str(kind).removesuffix("_node"))
        assert nodes.NODE_NAMES[node] == name
        assert f'main(["{node.value}", *sys.argv[1:]])' in script.read_text()
    cmake = (PACKAGE / "CMakeLists.txt").read_text()
    for kind in started.values():
        assert f"scripts/{kind}" in cmake


def test_launch_file_starts_the_maps_node_only_when_asked() -> None:
    launch = ET.parse(LAUNCH).getroot()
    args = {a.get("name"): a.get("default") for a in launch.iter("arg")}
    assert args["maps"] == "false"
    maps = next(n for n in launch.iter("node") if n.get("name") == "taunav_maps")
    assert maps.get("if") == "$(arg maps)"
    # With the combined node, the maps node needs its flow published.
    combined = next(n for n in launch.iter("node") if n.get("name") == "taunav_combined")
    flow = [p for p in combined.iter("param") if p.get("name") == "ros/publish_flow"]
    assert [(p.get("if"), p.get("value")) for p in flow] == [("$(arg maps)", "true")]


def test_launch_file_remaps_the_default_topics_relative_to_its_namespace() -> None:
    launch = ET.parse(LAUNCH).getroot()
    remapped = {r.get("from") for r in launch.iter("remap")}
    for key in ("image", "camera_info", "cmd_vel", "imu", "odom"):
        assert nodes.TOPICS[key].lstrip("/") in remapped


def test_package_manifests_name_their_packages() -> None:
    for name in ("taunav_ros1", "taunav_msgs"):
        manifest = ET.parse(ROS1 / name / "package.xml").getroot()
        assert manifest.findtext("name") == name
        assert manifest.findtext("buildtool_depend") == "catkin"
    depends = {e.text for e in ET.parse(PACKAGE / "package.xml").getroot().iter("exec_depend")}
    assert {"rospy", "sensor_msgs", "geometry_msgs", "taunav_msgs"} <= depends


@pytest.mark.parametrize("name", MSG_NAMES)
def test_catkin_messages_are_the_single_source(name: str) -> None:
    path = ROS1 / "taunav_msgs" / "msg" / f"{name}.msg"
    assert path.read_text(encoding="utf-8") == msg_text(name)
    assert f"{name}.msg" in (ROS1 / "taunav_msgs" / "CMakeLists.txt").read_text()


def test_setup_script_is_valid_bash_and_installs_the_issue_packages() -> None:
    assert os.access(SETUP, os.X_OK)
    subprocess.run(["bash", "-n", str(SETUP)], check=True)  # syntax only: runs nothing
    text = SETUP.read_text()
    for package in (
        "python3-rospy", "python3-rosmaster", "python3-rostopic", "python3-genpy",
        "python3-sensor-msgs", "python3-geometry-msgs", "python3-std-msgs", "ros-core",
    ):  # fmt: skip
        assert package in text
    assert "--system-site-packages" in text


def test_param_names_follow_the_private_namespace_convention() -> None:
    assert nodes.param_name("spa.alpha_s") == "~spa/alpha_s"
    assert nodes.param_name("layout") == "~layout"
    assert nodes.param_value((250, 150, 250)) == [250, 150, 250]
    assert nodes.param_value(SimOnDone.RESET) == "reset"
    assert nodes.param_value(None) is None


def test_main_without_a_node_is_exit_2_with_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert nodes.main(["walk"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "expected one node name (flow, tau, controller, combined, sim, maps)" in err
    assert nodes.main([]) == 2


def test_main_prints_the_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    assert nodes.main(["--defaults"]) == 0
    assert yaml.safe_load(capsys.readouterr().out) == yaml.safe_load(nodes.defaults_yaml())


class _Logger:
    def __init__(self) -> None:
        self.lines: list[str] = []

    def logwarn(self, line: str) -> None:
        self.lines.append(line)


def test_warnings_are_throttled_per_kind_not_per_call_site() -> None:
    logger = _Logger()
    warn = runtime.Warner(logger, period_s=60.0)
    for k in range(5):
        warn(f"image dropped: stamp {k}.5 s is not after the previous one")
    warn("camera_info ignored: all zero")
    assert logger.lines == [
        "image dropped: stamp 0.5 s is not after the previous one",
        "camera_info ignored: all zero",
    ]
    fast = runtime.Warner(logger, period_s=0.0)
    fast("a 1")
    fast("a 2")
    assert logger.lines[-2:] == ["a 1", "a 2"]
