"""ament_python package of taunav's ROS 2 nodes; the code lives in taunav.ros.ros2."""

from pathlib import Path

from setuptools import setup

PACKAGE = "taunav_ros"
HERE = Path(__file__).parent

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=[PACKAGE],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/launch", [str(p.relative_to(HERE)) for p in HERE.glob("launch/*.py")]),
        (f"share/{PACKAGE}/config", [str(p.relative_to(HERE)) for p in HERE.glob("config/*.yaml")]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="taunav",
    maintainer_email="taunav@example.org",
    description="ROS 2 nodes of taunav (thin wrappers over taunav.ros.ros2)",
    license="BSD-2-Clause",
    entry_points={
        "console_scripts": [
            "flow = taunav.ros.ros2.nodes:flow_main",
            "tau = taunav.ros.ros2.nodes:tau_main",
            "controller = taunav.ros.ros2.nodes:controller_main",
            "combined = taunav.ros.ros2.nodes:combined_main",
            # The only executable that imports the simulator.
            "sim = taunav.ros.ros2.sim_node:sim_main",
            # The keypoint map and flow histogram as images (off by default in the launch file).
            "maps = taunav.ros.ros2.maps_node:maps_main",
        ],
    },
)
