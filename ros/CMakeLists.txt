# The catkin workspace of cmpcc's ROS 1 packages (docs/ros.md). Built by scripts/build_ros.sh
# into build-ros/ against the libraries of the project's own build/ tree.
cmake_minimum_required(VERSION 3.16)
project(cmpcc_ros_workspace)
find_package(catkin REQUIRED)
catkin_workspace()
