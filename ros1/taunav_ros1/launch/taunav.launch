<?xml version="1.0"?>
<!--
  taunav on ROS 1: the thesis's three nodes (Optical Flow, Tau Computation, Controller), or the
  combined node, between a camera and a Jackal's velocity controller; optionally taunav's own
  simulator as the robot.

    roslaunch taunav_ros1 taunav.launch                       # a real Jackal (/front/image_raw)
    roslaunch taunav_ros1 taunav.launch use_sim_time:=true    # Gazebo (jackal_gazebo)
    roslaunch taunav_ros1 taunav.launch sim:=true             # taunav's simulator, no Gazebo
    roslaunch taunav_ros1 taunav.launch combined:=true image:=/camera/image_raw
    roslaunch taunav_ros1 taunav.launch maps:=true            # + keypoint map, flow histogram

  Parameters: config (a YAML file of private parameters per node; default: the defaults, see
  config/defaults.yaml), or edit single values with rosparam before the launch.
-->
<launch>
  <arg name="ns" default="/" doc="namespace of the nodes and of their relative topics"/>
  <arg name="combined" default="false" doc="one combined node instead of three"/>
  <arg name="sim" default="false" doc="start taunav's simulator as the robot (no Gazebo)"/>
  <arg name="maps" default="false"
       doc="also publish the keypoint map and flow histogram images (the maps node)"/>
  <arg name="use_sim_time" default="$(arg sim)" doc="true with Gazebo or taunav's simulator"/>
  <arg name="world" default="corridor" doc="simulator world: bundled id or .yaml path"/>
  <arg name="seed" default="0" doc="simulator episode seed"/>
  <arg name="lockstep" default="false" doc="simulator waits for each command (not real time)"/>
  <arg name="config" default="$(find taunav_ros1)/config/defaults.yaml"
       doc="private parameters of the nodes (sections taunav_flow, taunav_tau, ...)"/>
  <arg name="image" default="front/image_raw" doc="camera image topic (sensor_msgs/Image)"/>
  <arg name="camera_info" default="front/camera_info" doc="camera info topic"/>
  <arg name="cmd_vel" default="jackal_velocity_controller/cmd_vel" doc="velocity command topic"/>
  <arg name="imu" default="imu/data"
       doc="yaw rate of perception/derotation: imu (sensor_msgs/Imu, ros/yaw_rate_source imu)"/>
  <arg name="odom" default="odom"
       doc="yaw rate of perception/derotation: imu (nav_msgs/Odometry, ros/yaw_rate_source odom)"/>
  <arg name="output" default="screen" doc="where the nodes log: screen or log"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <group ns="$(arg ns)">
    <remap from="front/image_raw" to="$(arg image)"/>
    <remap from="front/camera_info" to="$(arg camera_info)"/>
    <remap from="jackal_velocity_controller/cmd_vel" to="$(arg cmd_vel)"/>
    <remap from="imu/data" to="$(arg imu)"/>
    <remap from="odom" to="$(arg odom)"/>
    <rosparam command="load" file="$(arg config)"/>

    <group unless="$(arg combined)">
      <node pkg="taunav_ros1" type="flow_node" name="taunav_flow" output="$(arg output)"/>
      <node pkg="taunav_ros1" type="tau_node" name="taunav_tau" output="$(arg output)"/>
      <node pkg="taunav_ros1" type="controller_node" name="taunav_controller"
            output="$(arg output)"/>
    </group>
    <node if="$(arg combined)" pkg="taunav_ros1" type="combined_node" name="taunav_combined"
          output="$(arg output)">
      <!-- The maps node reads the flow: the combined node publishes it then. -->
      <param if="$(arg maps)" name="ros/publish_flow" value="true"/>
    </node>
    <node if="$(arg maps)" pkg="taunav_ros1" type="maps_node" name="taunav_maps"
          output="$(arg output)"/>

    <node if="$(arg sim)" pkg="taunav_ros1" type="sim_node" name="taunav_sim"
          output="$(arg output)">
      <param name="world" value="$(arg world)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
    </node>
  </group>
</launch>
