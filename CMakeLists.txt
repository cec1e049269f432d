cmake_minimum_required(VERSION 3.20)
project(cmpcc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CMPCC_BUILD_TESTS "Build the tests" ON)
option(CMPCC_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(CMPCC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Eigen and the standard library parsed once per library (and GoogleTest once for all tests)
# instead of once per file: about a quarter of each file's compile time.
option(CMPCC_PRECOMPILED_HEADERS "Precompile the third-party headers" ON)
option(CMPCC_FUZZ "Build only the libFuzzer targets of the file loaders (clang; fuzz/)" OFF)
# The Python package (python/, docs/python.md): ON when pybind11 and Python 3 are found, never in
# a sanitizer build (Python cannot load an ASan-instrumented module without preloading the
# runtime). Debian's /usr/bin/python3 unless -DPython3_EXECUTABLE says otherwise: another
# python3 earlier on PATH (pyenv) has neither Debian's numpy nor dask.
set(CMPCC_PYTHON_DEFAULT OFF)
if(NOT CMPCC_SANITIZE AND NOT CMPCC_FUZZ)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python of the cmpcc package")
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(CMPCC_PYTHON_DEFAULT ON)
  endif()
endif()
option(CMPCC_BUILD_PYTHON "Build the Python package (pybind11)" ${CMPCC_PYTHON_DEFAULT})
if(CMPCC_BUILD_PYTHON AND CMPCC_SANITIZE)
  message(FATAL_ERROR "CMPCC_BUILD_PYTHON cannot be combined with CMPCC_SANITIZE")
endif()

# Opt-in: compile for this machine's instruction set (AVX2 and FMA where present). Results are
# deterministic within one such build but differ in the last bits from the portable default (FMA
# fuses a * b + c), so they are not comparable bit for bit across builds or machines
# (docs/solver.md, "Host instruction set").
option(CMPCC_NATIVE_ARCH "Compile for the build machine's instruction set (-march=native)" OFF)

add_compile_options(-Wall -Wextra)
if(CMPCC_NATIVE_ARCH)
  add_compile_options(-march=native)
endif()
if(CMPCC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # Eigen forms row views of zero-size matrices (a stage's ng x 0 D at stage N) as null + offset,
    # never dereferenced; clang's pointer-overflow check flags that, gcc's does not
    # (docs/decisions.md, "The sanitizer tree is built by clang").
    add_compile_options(-fno-sanitize=pointer-overflow)
  endif()
endif()

# Compiles through ccache when it is installed. Paths are made relative to the source root, so
# a tree with the same layout elsewhere shares the cache: the mutation checks' scratch copy
# (tests/mutation, its build in <copy>/build as this one's is in <root>/build) then compiles
# only the file a mutation changes instead of the whole library (about six minutes of CI).
# The sloppiness lets the precompiled headers and freshly copied headers be cached.
option(CMPCC_CCACHE "Compile through ccache when it is found" ON)
if(CMPCC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(CMPCC_CCACHE_PROGRAM ccache)
  if(CMPCC_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${CMPCC_CCACHE_PROGRAM})
  endif()
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

if(CMPCC_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# Layers, innermost first. Each layer's sources are globbed from its own folder so that adding a
# file never needs an edit here; a layer may depend only on the layers listed before it.
#   core   (src/core, include/cmpcc/{core,trajectory,geometry,qp,mpc,planning,local}): math only, no I/O,
#          six libraries (below) and the umbrella cmpcc::cmpcc over them
#   io     (src/io, include/cmpcc/io): file formats, depends on core
#   sim    (src/sim, include/cmpcc/sim): quadrotor simulator and flight runs, depends on core
#   node   (src/node, include/cmpcc/node): a flight-stack node's logic (ROS-free), depends on core
#   scenario (src/scenario, include/cmpcc/scenario): scenarios, depends on io and sim
#   report (src/report, include/cmpcc/report): HTML report writer
#   run    (src/run, include/cmpcc/run): a flight's output files, depends on scenario and report
#   cli    (src/cli): the `cmpcc` executable
# PRIVATE: the precompiled header is a build detail, never part of what the package exports.
set(CMPCC_LIBRARY_PCH_HEADERS <Eigen/Core> <Eigen/Dense> <Eigen/Geometry> <algorithm> <cmath>
  <limits> <memory> <optional> <sstream> <stdexcept> <string> <vector>)

# The core's libraries, so that a user takes only the part they need (the solver without the MPC
# or the planner): one per concept, each from the src/core folders it lists, linking the ones
# named after them.
#   cmpcc_base       (cmpcc::base)       core: the settings tables, the one number text (parse, format)
#   cmpcc_qp         (cmpcc::qp)         qp: the OCP-QP and the interior-point solver; base
#   cmpcc_geometry   (cmpcc::geometry)   trajectory, geometry: references and their projection,
#                                        polyhedra, corridors, polygon tubes; base
#   cmpcc_local      (cmpcc::local)      local: the local corridor cut from a point cloud; geometry
#   cmpcc_controller (cmpcc::controller) mpc: the CMPCC problem and controller; qp, geometry, local
#   cmpcc_planner    (cmpcc::planner)    planning: the global planner; controller (its reference
#                                        optimiser uses the controller's triple integrator)
function(cmpcc_add_core_library target export_name)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "FOLDERS;LINKS")
  set(sources "")
  foreach(folder ${arg_FOLDERS})
    if(folder STREQUAL "core")
      file(GLOB folder_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.cpp)
    else()
      file(GLOB_RECURSE folder_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/${folder}/*.cpp)
    endif()
    list(APPEND sources ${folder_sources})
  endforeach()
  add_library(${target} ${sources})
  add_library(cmpcc::${export_name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen ${arg_LINKS})
  if(CMPCC_PRECOMPILED_HEADERS)
    if(target STREQUAL "cmpcc_base")
      target_precompile_headers(${target} PRIVATE ${CMPCC_LIBRARY_PCH_HEADERS})
    else()
      target_precompile_headers(${target} REUSE_FROM cmpcc_base)
    endif()
  endif()
endfunction()
cmpcc_add_core_library(cmpcc_base base FOLDERS core)
cmpcc_add_core_library(cmpcc_qp qp FOLDERS qp LINKS cmpcc_base)
cmpcc_add_core_library(cmpcc_geometry geometry FOLDERS trajectory geometry LINKS cmpcc_base)
cmpcc_add_core_library(cmpcc_local local FOLDERS local LINKS cmpcc_geometry)
cmpcc_add_core_library(cmpcc_controller controller FOLDERS mpc LINKS cmpcc_qp cmpcc_geometry cmpcc_local)
cmpcc_add_core_library(cmpcc_planner planner FOLDERS planning LINKS cmpcc_controller)
set(CMPCC_CORE_LIBRARIES cmpcc_base cmpcc_qp cmpcc_geometry cmpcc_local cmpcc_controller cmpcc_planner)
# The umbrella of all of them, under the name the package has always had.
add_library(cmpcc_core INTERFACE)
add_library(cmpcc::cmpcc ALIAS cmpcc_core)
set_target_properties(cmpcc_core PROPERTIES EXPORT_NAME cmpcc)
target_link_libraries(cmpcc_core INTERFACE ${CMPCC_CORE_LIBRARIES})

# A layer library from the sources under src/<folder>; an interface library while it has none.
function(cmpcc_add_layer target folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${folder}/*.cpp)
  if(sources)
    add_library(${target} ${sources})
    target_link_libraries(${target} PUBLIC cmpcc_core ${ARGN})
    if(CMPCC_PRECOMPILED_HEADERS)
      target_precompile_headers(${target} REUSE_FROM cmpcc_base)
    endif()
  else()
    add_library(${target} INTERFACE)
    target_link_libraries(${target} INTERFACE cmpcc_core)
  endif()
endfunction()

cmpcc_add_layer(cmpcc_io io yaml-cpp nlohmann_json::nlohmann_json)
add_library(cmpcc::io ALIAS cmpcc_io)
set_target_properties(cmpcc_io PROPERTIES EXPORT_NAME io)
cmpcc_add_layer(cmpcc_sim sim)
# The logic of a flight-stack node (ROS 1 in ros/, a ROS 2 node later): core only, no middleware.
cmpcc_add_layer(cmpcc_node node)
add_library(cmpcc::node ALIAS cmpcc_node)
set_target_properties(cmpcc_node PROPERTIES EXPORT_NAME node)
# Scenarios: a reference, a corridor and disturbances together, built in or loaded from YAML.
cmpcc_add_layer(cmpcc_scenario scenario cmpcc_io cmpcc_sim yaml-cpp)

include(cmake/report_bundle.cmake)
# Flight runs as files: run log, summary.json, report_data.json; depends on scenario and report.
cmpcc_add_layer(cmpcc_run run cmpcc_scenario cmpcc_report nlohmann_json::nlohmann_json)

file(GLOB_RECURSE CMPCC_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(cmpcc_cli ${CMPCC_CLI_SOURCES})
set_target_properties(cmpcc_cli PROPERTIES OUTPUT_NAME cmpcc RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(cmpcc_cli PRIVATE CMPCC_VERSION="${PROJECT_VERSION}")
target_link_libraries(cmpcc_cli PRIVATE cmpcc_core cmpcc_io cmpcc_sim cmpcc_scenario cmpcc_report cmpcc_run CLI11::CLI11
  nlohmann_json::nlohmann_json)

# Which layer (target) each folder of include/cmpcc and src belongs to, and which layers each
# target links: written for the layering test (cmake/check_layers.cmake), which fails when a
# file includes a header of a layer its target does not link.
set(CMPCC_LAYER_FOLDERS trajectory=cmpcc_geometry geometry=cmpcc_geometry qp=cmpcc_qp
  mpc=cmpcc_controller planning=cmpcc_planner local=cmpcc_local core=cmpcc_base io=cmpcc_io sim=cmpcc_sim node=cmpcc_node scenario=cmpcc_scenario
  report=cmpcc_report run=cmpcc_run cli=cmpcc_cli)
set(CMPCC_LAYER_TARGETS ${CMPCC_CORE_LIBRARIES} cmpcc_core cmpcc_io cmpcc_sim cmpcc_node cmpcc_scenario cmpcc_report cmpcc_run cmpcc_cli)
function(cmpcc_layer_links target out)
  set(found "")
  get_target_property(direct ${target} LINK_LIBRARIES)
  get_target_property(interface ${target} INTERFACE_LINK_LIBRARIES)
  foreach(library ${direct} ${interface})
    if(library IN_LIST CMPCC_LAYER_TARGETS AND NOT library STREQUAL target)
      cmpcc_layer_links(${library} indirect)
      list(APPEND found ${library} ${indirect})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES found)
  set(${out} "${found}" PARENT_SCOPE)
endfunction()
set(CMPCC_LAYER_TABLE "")
foreach(entry ${CMPCC_LAYER_FOLDERS})
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 folder)
  list(GET pair 1 target)
  string(APPEND CMPCC_LAYER_TABLE "set(CMPCC_OWNER_${folder} ${target})\n")
endforeach()
foreach(target ${CMPCC_LAYER_TARGETS})
  cmpcc_layer_links(${target} links)
  string(APPEND CMPCC_LAYER_TABLE "set(CMPCC_LINKS_${target} \"${links}\")\n")
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/cmpcc_layers.cmake "${CMPCC_LAYER_TABLE}")

# Installed CMake package: find_package(cmpcc) gives cmpcc::cmpcc (core), cmpcc::io (file
# formats), cmpcc::sim (the simulator, for users who fly in their own loop) and cmpcc::node (a
# flight-stack node's logic, for other middleware), with exactly
# their headers; scenario, report and run are the command line's layers and stay inside.
include(CMakePackageConfigHelpers)
add_library(cmpcc::sim ALIAS cmpcc_sim)
set_target_properties(cmpcc_sim PROPERTIES EXPORT_NAME sim)
install(TARGETS ${CMPCC_CORE_LIBRARIES} cmpcc_core cmpcc_io cmpcc_sim cmpcc_node EXPORT cmpccTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS cmpcc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/cmpcc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN "scenario" EXCLUDE PATTERN "report" EXCLUDE PATTERN "run" EXCLUDE)
install(EXPORT cmpccTargets NAMESPACE cmpcc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cmpcc)
configure_package_config_file(cmake/cmpccConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmpccConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cmpcc)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmpccConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmpccConfig.cmake ${PROJECT_BINARY_DIR}/cmpccConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cmpcc)

# The same targets and the scenario layer from this build tree, for the ROS workspace (ros/,
# scripts/build_ros.sh): its nodes link the libraries of this very build without an install.
set_target_properties(cmpcc_scenario PROPERTIES EXPORT_NAME scenario)
set_target_properties(cmpcc_report PROPERTIES EXPORT_NAME report)
set_target_properties(cmpcc_run PROPERTIES EXPORT_NAME run)
export(TARGETS ${CMPCC_CORE_LIBRARIES} cmpcc_core cmpcc_io cmpcc_sim cmpcc_node cmpcc_scenario cmpcc_report cmpcc_run NAMESPACE cmpcc::
  FILE ${PROJECT_BINARY_DIR}/cmpccBuildTreeTargets.cmake)

if(CMPCC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CMPCC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(CMPCC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
