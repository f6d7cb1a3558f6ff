"""The ROS 2 packages and scripts, and the adapter's conversions and options.

The first part needs no middleware: the interface package's messages are the single source,
the parameter file is the defaults, the launch file and the ament package name what exists,
the shell scripts parse and ``ros2_env.sh`` is idempotent. The second (marked ros2) converts
real rclpy messages.
"""

from __future__ import annotations

import ast
import importlib
import math
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from taunav.errors import ConfigError, InputError
from taunav.ros.core import (
    NODE_NAMES,
    NODE_PARAMETERS,
    TOPICS,
    OpticalFlowData,
    TauValuesData,
    TwistData,
    array_to_image,
    image_to_array,
)
from taunav.ros.msgdefs import MSG_NAMES, msg_text
from taunav.ros.options import SIM_CONFIG_SECTIONS, SIM_OPTIONS
from taunav.ros.ros2 import nodes
from taunav.ros.ros2.messages import (
    camera_info_from_msg,
    clock_msg,
    flow_from_msg,
    flow_to_msg,
    image_from_msg,
    image_to_msg,
    odometry_msg,
    stamp_of,
    taus_from_msg,
    taus_to_msg,
    twist_from_msg,
    twist_to_msg,
)
from taunav.ros.ros2.parameters import (
    MAPS_NODE_NAME,
    SIM_NODE_NAME,
    ImageTransport,
    Ros2Options,
    apply_options,
    default_parameters_yaml,
    option_specs,
    ros_value,
)
from taunav.sim.world import Pose2D

ROOT = Path(__file__).resolve().parents[2]
ROS2 = ROOT / "ros2"
EXECUTABLES = ("flow", "tau", "controller", "combined", "sim", "maps")


# -- packages, files, scripts (no middleware) ------------------------------------------------


@pytest.mark.parametrize("name", MSG_NAMES)
def test_interface_package_messages_are_the_single_source(name: str) -> None:
    # rosidl builds ros2/taunav_msgs/msg/*.msg: symlinks to (or copies of) taunav/ros/msg.
    path = ROS2 / "taunav_msgs" / "msg" / f"{name}.msg"
    assert path.read_text(encoding="utf-8") == msg_text(name)
    cmake = (ROS2 / "taunav_msgs" / "CMakeLists.txt").read_text(encoding="utf-8")
    assert f'"msg/{name}.msg"' in cmake


def test_parameter_file_is_every_default() -> None:
    path = ROS2 / "taunav_ros" / "config" / "taunav.yaml"
    assert path.read_text(encoding="utf-8") == default_parameters_yaml(), (
        "stale: python -m taunav.ros.ros2.parameters > ros2/taunav_ros/config/taunav.yaml"
    )
    document = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert list(document) == [
        f"/**/{node}" for node in (*NODE_NAMES, SIM_NODE_NAME, MAPS_NODE_NAME)
    ]
    assert document["/**/maps"]["ros__parameters"]["maps"]["period_s"] == 1.0
    controller = document["/**/controller"]["ros__parameters"]
    assert controller["spa"]["alpha_s"] == 0.4  # thesis 3.2.1
    assert controller["ros"]["tick_hz"] == 10.0
    combined = document["/**/combined"]["ros__parameters"]
    assert combined["perception"]["max_features"] == [250, 150, 250]  # thesis ch. 5 strips


def test_node_parameter_names_are_unique_and_dotted() -> None:
    for node in NODE_NAMES:
        names = [s.name for s in (*NODE_PARAMETERS[node], *option_specs(node))]
        assert len(names) == len(set(names)), node
        assert all(re.fullmatch(r"[a-z_]+(\.[a-z_]+)*", n) for n in names), node


def _setup_py_entry_points() -> dict[str, str]:
    """console_scripts of the ament package: executable -> "module:function"."""
    tree = ast.parse((ROS2 / "taunav_ros" / "setup.py").read_text(encoding="utf-8"))
    entries = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            match = re.fullmatch(r"(\w+) = ([\w.]+:\w+)", node.value)
            if match:
                entries[match.group(1)] = match.group(2)
    return entries


def test_ament_package_executables_exist() -> None:
    entries = _setup_py_entry_points()
    assert list(entries) == list(EXECUTABLES)
    for name, target in entries.items():
        module, function = target.split(":")
        assert callable(getattr(importlib.import_module(module), function)), name
        # Only the simulator's executable loads the simulator.
        assert (module == "taunav.ros.ros2.sim_node") == (name == "sim"), name
        assert target != "taunav.ros.ros2.nodes:sim_main"
    assert not hasattr(nodes, "sim_main")
    package = (ROS2 / "taunav_ros" / "package.xml").read_text(encoding="utf-8")
    assert "<build_type>ament_python</build_type>" in package
    assert (ROS2 / "taunav_ros" / "resource" / "taunav_ros").exists()


def test_launch_file_names_real_executables_nodes_and_topics() -> None:
    text = (ROS2 / "taunav_ros" / "launch" / "taunav.launch.py").read_text(encoding="utf-8")
    tree = ast.parse(text)  # it needs launch_ros to run; here: what it refers to
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call)]
    launched = {}
    for call in calls:
        if getattr(call.func, "id", None) == "Node":
            kw = {k.arg: k.value for k in call.keywords}
            launched[ast.literal_eval(kw["executable"])] = ast.literal_eval(kw["name"])
    assert launched == {"flow": "optical_flow", "tau": "tau_computation",
                        "controller": "controller", "combined": "combined",
                        "sim": SIM_NODE_NAME, "maps": MAPS_NODE_NAME}  # fmt: skip
    assert set(launched.values()) == {*NODE_NAMES, SIM_NODE_NAME, MAPS_NODE_NAME}
    # The maps node is off by default; with the combined node it needs the flow published.
    assert 'DeclareLaunchArgument("maps", default_value="false")' in text
    assert '{"ros.publish_flow": True}' in text
    for key in ("image", "camera_info", "cmd_vel", "imu", "odom"):
        assert f'"{TOPICS[key]}"' in text  # remapped from the nodes' default topics
    # The yaw-rate topics (perception.derotation: imu) are remapped for the nodes that read
    # them and the simulator that publishes its gyro.
    assert text.count("*yaw_rate]") == 4


def test_shell_scripts_parse() -> None:
    for script in ("setup_ros2.sh", "ros2_env.sh"):
        subprocess.run(["bash", "-n", str(ROOT / "scripts" / script)], check=True)


def test_ros2_env_is_idempotent_and_puts_the_build_first() -> None:
    script = ROOT / "scripts" / "ros2_env.sh"
    out = subprocess.run(
        ["bash", "-c", (f'source "{script}" 2>/dev/null; source "{script}" 2>/dev/null; '
                        'echo "$LD_LIBRARY_PATH"; echo "$PYTHONPATH"; echo "$AMENT_PREFIX_PATH"; '
                        'echo "$RMW_IMPLEMENTATION"; echo "$TAUNAV_ROS2_PREFIX"')],
        env={"PATH": os.environ["PATH"], "HOME": os.environ.get("HOME", "/")},
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    ld_path, python_path, ament, rmw, prefix = out.stdout.splitlines()
    install = ROOT / "build" / "ros2" / "install"
    assert prefix == str(install)
    assert ld_path.split(":") == [str(install / "lib"), str(ROOT / ".venv" / "lib")]
    assert python_path == str(install / "lib" / "python3.11" / "site-packages")
    assert ament.split(":") == [str(install), str(ROOT / ".venv")]
    assert rmw == "rmw_fastrtps_cpp"


def test_setup_script_is_idempotent_in_its_checks() -> None:
    text = (ROOT / "scripts" / "setup_ros2.sh").read_text(encoding="utf-8")
    # Every step has a "done already" branch; the requirements it pins are the ones it checks.
    assert text.count("already") >= 4
    pins = (ROS2 / "requirements.txt").read_text(encoding="utf-8")
    assert "ros-kilted-rclpy==" in pins
    assert "ros-kilted-rmw-fastrtps-cpp==" in pins
    assert "colcon-common-extensions==" in pins


# -- options ----------------------------------------------------------------------------------


def test_adapter_options_validate_with_the_key_in_the_message() -> None:
    assert Ros2Options().tick_hz == 10.0
    changed = apply_options(Ros2Options(), {"ros.tick_hz": 20, "ros.image_transport": "compressed"})
    assert changed.tick_hz == 20.0
    assert changed.image_transport is ImageTransport.COMPRESSED
    with pytest.raises(ConfigError, match=r"ros\.tick_hz"):
        apply_options(Ros2Options(), {"ros.tick_hz": 0.0})
    with pytest.raises(ConfigError, match="image_transport"):
        apply_options(Ros2Options(), {"ros.image_transport": "theora"})
    with pytest.raises(ConfigError, match="unknown"):
        apply_options(Ros2Options(), {"ros.tick_rate": 5.0})


def test_sim_node_parameters_are_the_shared_table() -> None:
    # The same names and defaults as the ROS 1 node's private parameters (taunav.ros.options).
    path = ROS2 / "taunav_ros" / "config" / "taunav.yaml"
    sim = yaml.safe_load(path.read_text(encoding="utf-8"))["/**/sim"]["ros__parameters"]
    assert {k: v for k, v in sim.items() if k in SIM_OPTIONS} == {
        name: spec.default for name, spec in SIM_OPTIONS.items()
    }
    assert set(sim) == {*SIM_OPTIONS, *SIM_CONFIG_SECTIONS}
    assert sim["lockstep"] is False  # real time by default, as Gazebo


def test_option_specs_declare_what_each_node_uses() -> None:
    assert [s.name for s in option_specs("optical_flow")] == ["ros.image_transport"]
    assert [s.name for s in option_specs("controller")] == [
        "ros.tick_hz", "ros.use_camera_info", "ros.cmd_vel_stamped",
    ]  # fmt: skip
    combined = {s.name: s for s in option_specs("combined")}
    assert combined["ros.publish_debug_image"].default is False
    assert combined["ros.image_transport"].choices == ("raw", "compressed")


def test_ros_values_become_configuration_values() -> None:
    import array  # noqa: PLC0415  # what rclpy hands out for integer arrays

    assert ros_value(array.array("q", [250, 150, 250])) == (250, 150, 250)
    assert ros_value([1.0, 2.0]) == (1.0, 2.0)
    assert ros_value(0.3) == 0.3


# -- conversions of real rclpy messages --------------------------------------------------------


@pytest.mark.ros2
def test_image_round_trip_through_rclpy_messages(ros2: Any) -> None:
    rng = np.random.default_rng(0)
    frame = rng.integers(0, 256, size=(480, 752), dtype=np.uint8)
    data = array_to_image(frame, stamp_s=12.5, frame_id="front_camera", step=768)  # padded rows
    msg = image_to_msg(ros2, data)
    assert isinstance(msg, ros2.Image)
    assert (msg.height, msg.width, msg.step, msg.encoding) == (480, 752, 768, "mono8")
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (12, 500_000_000)
    back = image_from_msg(msg)
    assert back == data
    np.testing.assert_array_equal(image_to_array(back), frame)


@pytest.mark.ros2
def test_bad_image_fields_reach_the_core_unchanged_and_fail_there(ros2: Any) -> None:
    msg = image_to_msg(ros2, array_to_image(np.zeros((4, 6), np.uint8), stamp_s=1.0))
    msg.encoding = "yuv422"
    with pytest.raises(InputError, match="yuv422"):
        image_to_array(image_from_msg(msg))


@pytest.mark.ros2
def test_flow_taus_twist_round_trips(ros2: Any) -> None:
    flow = OpticalFlowData(stamp_s=3.25, frame_id="cam", height=120, width=188, dt=1 / 30,
                           x=[1.5, 2.0], y=[3.0, 4.0], vx=[-1.0, 0.5], vy=[0.0, 2.0])  # fmt: skip
    msg = flow_to_msg(ros2, flow)
    assert isinstance(msg, ros2.OpticalFlow)
    back = flow_from_msg(msg)
    assert (back.stamp_s, back.frame_id, back.height, back.width) == (3.25, "cam", 120, 188)
    assert back.dt == pytest.approx(1 / 30)
    for name in ("x", "y", "vx", "vy"):
        np.testing.assert_array_equal(getattr(back, name), getattr(flow, name))

    taus = TauValuesData(stamp_s=4.0, frame_id="cam", height=120, width=188,
                         tau_fl=2.5, tau_fr=-1.0, tau_l=1.0, tau_r=math.nan,
                         tau_c=float("inf"))  # fmt: skip
    wire = taus_to_msg(ros2, taus)
    # NaN or inf cannot be a tau on the wire: they go out as -1 (missing).
    assert (wire.tau_fl, wire.tau_fr, wire.tau_l, wire.tau_r, wire.tau_c) == (
        2.5, -1.0, 1.0, -1.0, -1.0)  # fmt: skip
    assert taus_from_msg(wire).tau_fl == 2.5
    assert stamp_of(wire) == 4.0
    counted = TauValuesData(stamp_s=4.0, frame_id="cam", height=120, width=188, tau_fl=2.5,
                            tau_fr=-1.0, tau_l=1.0, tau_r=-1.0, tau_c=-1.0, dt=0.0625,
                            regions=("left", "right"), counts=(2, 0), samples=[1.5, 2.5],
                            unmeasured=9, approaching=(4, 1))  # fmt: skip
    wire = taus_to_msg(ros2, counted)
    assert wire.unmeasured == 9
    back_taus = taus_from_msg(wire)
    assert (back_taus.counts, back_taus.unmeasured) == ((2, 0), 9)
    assert back_taus.approaching == (4, 1)
    assert back_taus.samples.tolist() == [1.5, 2.5]

    twist = twist_to_msg(ros2, TwistData(0.5, -0.25))
    assert (twist.linear.x, twist.angular.z, twist.linear.y, twist.angular.x) == (0.5, -0.25, 0, 0)
    assert twist_from_msg(twist) == TwistData(0.5, -0.25)
    twist.angular.z = math.nan
    with pytest.raises(InputError, match="angular_z"):
        twist_from_msg(twist)


@pytest.mark.ros2
def test_camera_info_odometry_and_clock(ros2: Any) -> None:
    info = ros2.CameraInfo()
    info.width, info.height = 752, 480
    info.k = [400.0, 0.0, 370.0, 0.0, 401.0, 245.0, 0.0, 0.0, 1.0]
    info.d = [0.1, -0.05, 0.0, 0.0, 0.0]
    intrinsics = camera_info_from_msg(info)
    assert (intrinsics.cx, intrinsics.cy, intrinsics.fx, intrinsics.fy) == (370, 245, 400, 401)
    assert intrinsics.distortion == (0.1, -0.05, 0.0, 0.0, 0.0)
    info.k = [0.0] * 9  # an uncalibrated camera
    with pytest.raises(InputError, match="not calibrated"):
        camera_info_from_msg(info)

    # Heading pi/2: the quaternion of a yaw of 90 degrees is (0, 0, sin 45, cos 45).
    odom = odometry_msg(ros2, pose=Pose2D(1.0, -2.0, math.pi / 2), stamp_s=7.0,
                        speed_mps=0.5, yaw_rate_radps=0.1)  # fmt: skip
    q = odom.pose.pose.orientation
    assert (q.z, q.w) == pytest.approx((math.sqrt(0.5), math.sqrt(0.5)))
    assert (odom.pose.pose.position.x, odom.pose.pose.position.y) == (1.0, -2.0)
    assert (odom.header.frame_id, odom.child_frame_id) == ("odom", "base_link")
    clock = clock_msg(ros2, 2.000000001)
    assert (clock.clock.sec, clock.clock.nanosec) == (2, 1)


def test_importing_the_adapter_needs_no_rclpy() -> None:
    code = "import sys, taunav.ros.ros2.nodes; assert 'rclpy' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)
