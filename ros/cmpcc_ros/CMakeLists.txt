cmake_minimum_required(VERSION 3.16)
project(cmpcc_ros)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS roscpp std_msgs geometry_msgs nav_msgs visualization_msgs
  rosgraph_msgs tf2_msgs quadrotor_msgs decomp_ros_msgs message_generation)
# The libraries of the project's own build tree (scripts/build_ros.sh passes CMPCC_BUILD_DIR):
# the nodes fly exactly the code that `cmpcc fly` flies.
set(CMPCC_BUILD_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../build" CACHE PATH "The cmpcc build tree")
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(${CMPCC_BUILD_DIR}/cmpccBuildTreeTargets.cmake)

add_message_files(FILES ControllerStatus.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
catkin_package(CATKIN_DEPENDS message_runtime roscpp std_msgs geometry_msgs nav_msgs
  visualization_msgs quadrotor_msgs decomp_ros_msgs)

include_directories(src ${catkin_INCLUDE_DIRS})
# Message conversions, parameters and markers, shared by the nodes.
add_library(cmpcc_ros_support src/conversions.cpp src/parameters.cpp src/parameter_table.cpp src/markers.cpp)
target_link_libraries(cmpcc_ros_support PUBLIC cmpcc::node cmpcc::run cmpcc::scenario cmpcc::io ${catkin_LIBRARIES})
add_dependencies(cmpcc_ros_support ${catkin_EXPORTED_TARGETS} ${${PROJECT_NAME}_EXPORTED_TARGETS})

add_executable(cmpcc_node src/cmpcc_node_main.cpp src/cmpcc_ros_node.cpp)
target_link_libraries(cmpcc_node cmpcc_ros_support)
add_executable(cmpcc_sim_node src/sim_node.cpp)
target_link_libraries(cmpcc_sim_node cmpcc_ros_support)

add_executable(cmpcc_latency_bench src/latency_bench.cpp)
target_link_libraries(cmpcc_latency_bench ${catkin_LIBRARIES})
add_dependencies(cmpcc_latency_bench ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

install(TARGETS cmpcc_node cmpcc_sim_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch rviz config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
