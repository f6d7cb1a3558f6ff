"""Launch taunav on a robot: optical flow -> tau -> controller, or the combined node.

Needs a full ROS 2 install (``launch`` and ``launch_ros``; not part of the pip wheels)::

    ros2 launch taunav_ros taunav.launch.py                          # three nodes
    ros2 launch taunav_ros taunav.launch.py combined:=true           # one low-latency node
    ros2 launch taunav_ros taunav.launch.py sim:=true lockstep:=true # taunav's simulator
    ros2 launch taunav_ros taunav.launch.py maps:=true               # + keypoint map, histogram
    ros2 launch taunav_ros taunav.launch.py image:=/camera/image_raw \
        cmd_vel:=/cmd_vel params:=/path/to/my.yaml use_sim_time:=true

Arguments: ``image``, ``camera_info``, ``cmd_vel``, ``imu``, ``odom`` (topic remaps; ``imu``
and ``odom`` are the yaw rate of ``perception.derotation: imu``, sensor_msgs/Imu or
nav_msgs/Odometry as ``ros.yaw_rate_source`` says), ``params`` (a ROS 2
parameter file; default this package's ``config/taunav.yaml`` with every default),
``combined`` (true = one process, image in, command out), ``sim`` (also start taunav's
simulator as the robot, with ``world``, ``seed`` and ``lockstep``; the same arguments as the
ROS 1 launch file), ``maps`` (also start the maps node: the keypoint map and the flow
histogram as images on ``/taunav/keypoint_map`` and ``/taunav/flow_histogram``; with
``combined:=true`` the combined node then publishes its flow), ``use_sim_time`` (default:
``sim``).
"""

from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, GroupAction
from launch.conditions import IfCondition, UnlessCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = "taunav_ros"


def generate_launch_description() -> LaunchDescription:
    """The taunav nodes with their topics remapped and parameters loaded."""
    defaults = str(Path(get_package_share_directory(PACKAGE)) / "config" / "taunav.yaml")
    image = LaunchConfiguration("image")
    camera_info = LaunchConfiguration("camera_info")
    cmd_vel = LaunchConfiguration("cmd_vel")
    imu = LaunchConfiguration("imu")
    odom = LaunchConfiguration("odom")
    params = LaunchConfiguration("params")
    combined = LaunchConfiguration("combined")
    sim = LaunchConfiguration("sim")
    maps = LaunchConfiguration("maps")
    sim_time = {"use_sim_time": LaunchConfiguration("use_sim_time")}
    # The simulator's options (taunav.ros.options.SimOptions); it publishes /clock itself.
    sim_options = {name: LaunchConfiguration(name) for name in ("world", "seed", "lockstep")}
    # Remaps of the nodes' default topics (taunav.ros.core.TOPICS).
    camera = [("/front/image_raw", image), ("/front/camera_info", camera_info)]
    command = [("/jackal_velocity_controller/cmd_vel", cmd_vel)]
    yaw_rate = [("/imu/data", imu), ("/odom", odom)]
    return LaunchDescription([
        DeclareLaunchArgument("image", default_value="/front/image_raw"),
        DeclareLaunchArgument("camera_info", default_value="/front/camera_info"),
        DeclareLaunchArgument("cmd_vel", default_value="/jackal_velocity_controller/cmd_vel"),
        DeclareLaunchArgument("imu", default_value="/imu/data"),
        DeclareLaunchArgument("odom", default_value="/odom"),
        DeclareLaunchArgument("params", default_value=defaults),
        DeclareLaunchArgument("combined", default_value="false"),
        DeclareLaunchArgument("sim", default_value="false"),
        DeclareLaunchArgument("maps", default_value="false"),
        DeclareLaunchArgument("world", default_value="corridor"),
        DeclareLaunchArgument("seed", default_value="0"),
        DeclareLaunchArgument("lockstep", default_value="false"),
        DeclareLaunchArgument("use_sim_time", default_value=sim),
        Node(package=PACKAGE, executable="flow", name="optical_flow",
             parameters=[params, sim_time], remappings=camera,
             condition=UnlessCondition(combined)),
        Node(package=PACKAGE, executable="tau", name="tau_computation",
             parameters=[params, sim_time], remappings=[*camera, *yaw_rate],
             condition=UnlessCondition(combined)),
        Node(package=PACKAGE, executable="controller", name="controller",
             parameters=[params, sim_time], remappings=command,
             condition=UnlessCondition(combined)),
        GroupAction(condition=IfCondition(combined), actions=[
            Node(package=PACKAGE, executable="combined", name="combined",
                 parameters=[params, sim_time], remappings=[*camera, *command, *yaw_rate],
                 condition=UnlessCondition(maps)),
            # The maps node reads the flow: the combined node publishes it then (after the
            # parameter file, so this wins).
            Node(package=PACKAGE, executable="combined", name="combined",
                 parameters=[params, sim_time, {"ros.publish_flow": True}],
                 remappings=[*camera, *command, *yaw_rate], condition=IfCondition(maps)),
        ]),
        Node(package=PACKAGE, executable="maps", name="maps",
             parameters=[params, sim_time], condition=IfCondition(maps)),
        Node(package=PACKAGE, executable="sim", name="sim",
             parameters=[params, sim_options], remappings=[*camera, *command, *yaw_rate],
             condition=IfCondition(sim)),
    ])  # fmt: skip
