cmake_minimum_required(VERSION 3.16)
project(quadrotor_msgs)
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)
# The so3 controller's message (default) or px4ctrl's, which adds `jerk` after `acceleration`:
# a stack accepts a publisher only when the MD5 sums agree, so the flavour is chosen at build
# time, not both at once under one name.
option(CMPCC_PX4CTRL_COMMAND "Build px4ctrl's PositionCommand (with jerk)" OFF)
if(CMPCC_PX4CTRL_COMMAND)
  set(position_command_folder msg_px4ctrl)
else()
  set(position_command_folder msg)
endif()
add_message_files(DIRECTORY ${position_command_folder} FILES PositionCommand.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)
