// cmpcc_node: CMPCC between a global planner and the flight controller (docs/ros.md).
#include <ros/ros.h>

#include <exception>
#include <iostream>
#include <string>

#include "cmpcc_ros_node.hpp"
#include "parameter_table.hpp"

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--parameter-table") {
    std::cout << cmpcc_ros::parameterTableMarkdown();
    return 0;
  }
  ros::init(argc, argv, "cmpcc_node");
  ros::NodeHandle node;
  ros::NodeHandle private_node("~");
  try {
    cmpcc_ros::CmpccRosNode cmpcc(node, private_node);
    ros::spin();
  } catch (const std::exception& error) {
    // Only set-up throws (bad parameters or files): the node refuses to start and says why.
    ROS_FATAL("cmpcc_node: %s", error.what());
    return 2;
  }
  return 0;
}
