"""ROS integration: node cores shared by the ROS 1 and ROS 2 adapters, and message definitions.

- :mod:`taunav.ros.core`: the whole middleware-neutral API (re-exported from the modules
  below): the Optical Flow, Tau Computation and Controller node cores of thesis 4.2 and a
  combined image-to-command node, wire conversions, camera intrinsics and node parameters.
- :mod:`taunav.ros.convert`: sensor_msgs/Image, OpticalFlow, TauValues and Twist <-> taunav
  values.
- :mod:`taunav.perception.intrinsics`: principal point from CameraInfo or a calibration YAML.
- :mod:`taunav.ros.params`: the nodes' parameters, derived from the configuration dataclasses.
- :mod:`taunav.ros.nodes`: the node cores.
- :mod:`taunav.ros.msgdefs`: ``OpticalFlow.msg`` and ``TauValues.msg`` (``taunav/ros/msg/``).

Importing this package imports nothing heavy; import the submodules you use.
"""

from __future__ import annotations

__all__ = ["convert", "core", "intrinsics", "msgdefs", "nodes", "params"]
