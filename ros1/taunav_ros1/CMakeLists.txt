cmake_minimum_required(VERSION 3.0.2)
project(taunav_ros1)

# Python nodes only: the code is the taunav package (pip), these are its launchers.
find_package(catkin REQUIRED)
catkin_package()

catkin_install_python(
  PROGRAMS
    scripts/flow_node
    scripts/tau_node
    scripts/controller_node
    scripts/combined_node
    scripts/sim_node
    scripts/maps_node
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
