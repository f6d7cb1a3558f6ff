<?xml version="1.0"?>
<package format="2">
  <name>taunav_ros1</name>
  <version>0.1.0</version>
  <description>
    ROS 1 nodes of taunav, camera-only navigation with time-to-transit (tau) motion primitives:
    Optical Flow, Tau Computation and Controller (thesis ch. 4.2, 5), a combined single-process
    node, and taunav's simulator as a robot. The nodes are taunav.ros.ros1.nodes; install the
    taunav Python package (pip) into the Python of your ROS installation.
  </description>
  <maintainer email="taunav@example.org">taunav</maintainer>
  <license>BSD-2-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>  <!-- the simulator node's odom -->
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>taunav_msgs</exec_depend>
</package>
