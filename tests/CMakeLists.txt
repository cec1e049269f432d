find_package(GTest REQUIRED)
find_package(ALGLIB REQUIRED)
include(GoogleTest)

# `cmpcc fly --bag` read back by ROS (tests/cli/fly_bag.cpp, CMPCC_ROSBAG_PYTHON and _TOOL).
# Debian's python3-rosbag (the reader) and its `rosbag` tool, looked for once here; without them
# the test still writes the bags and compares them, and skips the read-back saying why.
set(CMPCC_ROSBAG_PYTHON "")
set(CMPCC_ROSBAG_TOOL "")
if(EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import rosbag, genpy.dynamic"
    RESULT_VARIABLE cmpcc_rosbag_import OUTPUT_QUIET ERROR_QUIET)
  if(cmpcc_rosbag_import EQUAL 0)
    set(CMPCC_ROSBAG_PYTHON /usr/bin/python3)
    find_program(CMPCC_ROSBAG_PROGRAM rosbag)
    if(CMPCC_ROSBAG_PROGRAM)
      set(CMPCC_ROSBAG_TOOL ${CMPCC_ROSBAG_PROGRAM})
    else()
      # The reader without its command: the check fails rather than skips (rosbag info is part
      # of it).
      set(CMPCC_ROSBAG_TOOL rosbag)
    endif()
  endif()
endif()
if(CMPCC_ROSBAG_PYTHON)
  message(STATUS "cmpcc: the bag test reads bags with ${CMPCC_ROSBAG_PYTHON} (python3-rosbag)")
else()
  message(STATUS "cmpcc: python3-rosbag not importable by /usr/bin/python3; the bag read-back "
    "test will be skipped")
endif()

# Every tests/<layer>/*.cpp is one test executable named test_<layer>_<file>.
file(GLOB CMPCC_TEST_LAYERS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(layer ${CMPCC_TEST_LAYERS})
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${layer} OR layer STREQUAL "install" OR layer STREQUAL "data")
    continue()
  endif()
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  foreach(source ${test_sources})
    get_filename_component(stem ${source} NAME_WE)
    set(target test_${layer}_${stem})
    add_executable(${target} ${source})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${ALGLIB_INCLUDE_DIRS})
    target_link_libraries(${target} PRIVATE cmpcc_core cmpcc_io cmpcc_sim cmpcc_node cmpcc_scenario cmpcc_run cmpcc_report
      nlohmann_json::nlohmann_json yaml-cpp ${ALGLIB_LIB} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${target} PRIVATE
      CMPCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CMPCC_BINARY_DIR="${PROJECT_BINARY_DIR}"
      CMPCC_EXECUTABLE="$<TARGET_FILE:cmpcc_cli>" CMPCC_PROJECT_VERSION="${PROJECT_VERSION}"
      CMPCC_REPORT_BUNDLE_EXPECTED=${CMPCC_REPORT_BUNDLE_EXPECTED}
      CMPCC_ROSBAG_PYTHON="${CMPCC_ROSBAG_PYTHON}" CMPCC_ROSBAG_TOOL="${CMPCC_ROSBAG_TOOL}")
    if(CMPCC_SANITIZE)
      target_compile_definitions(${target} PRIVATE CMPCC_SANITIZED_BUILD=1)
    endif()
    if(CMPCC_NATIVE_ARCH)
      target_compile_definitions(${target} PRIVATE CMPCC_NATIVE_ARCH_BUILD=1)
    endif()
    # One precompiled header for every test executable (they share their flags and definitions).
    if(CMPCC_PRECOMPILED_HEADERS)
      if(NOT CMPCC_TEST_PCH_TARGET)
        target_precompile_headers(${target} PRIVATE <gtest/gtest.h> ${CMPCC_LIBRARY_PCH_HEADERS}
          <filesystem> <fstream> <functional> <random>)
        set(CMPCC_TEST_PCH_TARGET ${target})
      else()
        target_precompile_headers(${target} REUSE_FROM ${CMPCC_TEST_PCH_TARGET})
      endif()
    endif()
    add_dependencies(${target} cmpcc_cli)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
  endforeach()
endforeach()

# Every file includes only its own layer's headers and those of the layers its target links.
add_test(NAME layering_includes
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DLAYER_TABLE=${PROJECT_BINARY_DIR}/cmpcc_layers.cmake -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layering_includes PROPERTIES LABELS layering)

# docs/settings.md is `cmpcc settings --markdown`: generated from the settings description.
add_test(NAME cli_settings_doc_current
  COMMAND ${CMAKE_COMMAND} -DCMPCC=$<TARGET_FILE:cmpcc_cli> -DDOC=${PROJECT_SOURCE_DIR}/docs/settings.md
    -P ${PROJECT_SOURCE_DIR}/cmake/check_settings_doc.cmake)
set_tests_properties(cli_settings_doc_current PROPERTIES LABELS cli)

# One naming convention (docs/architecture.md, "Names"): the checker, then its self-test, which
# plants one name off each rule and fails unless every one is found.
if(NOT CMPCC_SANITIZE)
  find_program(CMPCC_LINT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT CMPCC_LINT_PYTHON)
    find_program(CMPCC_LINT_PYTHON NAMES python3 REQUIRED)
  endif()
  add_test(NAME naming_convention
    COMMAND ${CMPCC_LINT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check_naming.py ${PROJECT_SOURCE_DIR})
  add_test(NAME naming_convention_self_test
    COMMAND ${CMPCC_LINT_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/check_naming.py --self-test)
  set_tests_properties(naming_convention naming_convention_self_test PROPERTIES LABELS layering)
endif()

# The installed package works for a downstream project: install into a scratch prefix, then
# configure and build tests/install/downstream against it with find_package(cmpcc).
if(NOT CMPCC_SANITIZE)
  add_test(NAME install_package_downstream
    COMMAND ${CMAKE_COMMAND}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
      -DSCRATCH_DIR=${PROJECT_BINARY_DIR}/install-test
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
  set_tests_properties(install_package_downstream PROPERTIES LABELS install)
endif()

# ---- report: the HTML report in a real browser (docs/report.md) ----------------------------------
# Headless Chromium from Debian driven by playwright-core from report/node_modules; writes
# screenshots into test-artifacts/report. Needs scripts/setup.sh's npm ci and bundle build.
if(NOT CMPCC_SANITIZE)
  find_program(CMPCC_NODE node)
  add_test(NAME report_browser
    COMMAND ${CMPCC_NODE} ${PROJECT_SOURCE_DIR}/report/tests/browser.test.mjs
      --cmpcc $<TARGET_FILE:cmpcc_cli> --out ${PROJECT_BINARY_DIR}/test-artifacts/report)
  set_tests_properties(report_browser PROPERTIES LABELS browser TIMEOUT 300)
  # The same checks on a real 60 s `cmpcc fly` of the default scenario.
  add_test(NAME report_browser_fly
    COMMAND ${CMPCC_NODE} ${PROJECT_SOURCE_DIR}/report/tests/browser.test.mjs
      --cmpcc $<TARGET_FILE:cmpcc_cli> --out ${PROJECT_BINARY_DIR}/test-artifacts/report-fly
      --source fly)
  set_tests_properties(report_browser_fly PROPERTIES LABELS browser TIMEOUT 300)
endif()


# The ROS 1 packages (ros/, docs/ros.md), where Debian's catkin is installed: the workspace is
# built against this build tree first (a fixture), then each rostest starts its own master; one
# at a time, as they share the machine's ports.
if(NOT CMPCC_SANITIZE AND EXISTS /usr/share/catkin/cmake/catkinConfig.cmake)
  add_test(NAME ros_workspace_build COMMAND ${PROJECT_SOURCE_DIR}/scripts/build_ros.sh)
  set_tests_properties(ros_workspace_build PROPERTIES FIXTURES_SETUP ros_workspace LABELS ros
    TIMEOUT 900)
  set(CMPCC_ROS_TESTS md5 parameter_table launch_files parameters open_loop faults drop_in:uav_simulator
    drop_in:ego_planner drop_in:px4ctrl sim_wind latency closed_loop:room
    closed_loop:forest closed_loop:window)
  foreach(entry ${CMPCC_ROS_TESTS})
    string(REPLACE ":" ";" arguments ${entry})
    string(REPLACE ":" "_" name ${entry})
    add_test(NAME ros_${name} COMMAND ${PROJECT_SOURCE_DIR}/scripts/ros_test.sh ${arguments})
    set_tests_properties(ros_${name} PROPERTIES FIXTURES_REQUIRED ros_workspace
      RESOURCE_LOCK ros_master LABELS ros TIMEOUT 400)
  endforeach()
endif()
