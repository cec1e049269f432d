# libFuzzer targets for every file loader (docs/fuzzing.md), built by -DCMPCC_FUZZ=ON with clang
# in their own build folder (scripts/fuzz.sh: build-fuzz/). Only the loaders and the core
# sources they need are compiled, instrumented for coverage and with AddressSanitizer and
# UndefinedBehaviorSanitizer, to keep the CI step short.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CMPCC_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

set(CMPCC_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
                          -fno-omit-frame-pointer)
file(GLOB CMPCC_FUZZ_IO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
set(src ${PROJECT_SOURCE_DIR}/src)
add_library(cmpcc_fuzz_loaders STATIC
  ${CMPCC_FUZZ_IO_SOURCES}
  ${src}/scenario/scenario_file.cpp
  ${src}/scenario/monte_carlo_settings.cpp
  ${src}/sim/flight_faults.cpp
  ${src}/sim/disturbance.cpp
  ${src}/sim/disturbance_fields.cpp
  ${src}/sim/local_cloud_settings.cpp
  ${src}/sim/range_sensor_settings.cpp
  ${src}/sim/quadrotor_params.cpp
  ${src}/sim/random.cpp
  ${src}/core/planning/planner_settings.cpp
  ${src}/core/number_text.cpp
  ${src}/core/setting_fields.cpp
  ${src}/core/trajectory/trajectory.cpp
  ${src}/core/trajectory/interpolation.cpp
  ${src}/core/geometry/polyhedron.cpp
  ${src}/core/geometry/polyhedron_cleanup.cpp
  ${src}/core/geometry/chebyshev_center.cpp
  ${src}/core/geometry/linear_program.cpp)
target_include_directories(cmpcc_fuzz_loaders PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(cmpcc_fuzz_loaders PUBLIC Eigen3::Eigen yaml-cpp)
target_compile_options(cmpcc_fuzz_loaders PUBLIC ${CMPCC_FUZZ_SANITIZERS}
                                                 -fsanitize=fuzzer-no-link)
target_link_options(cmpcc_fuzz_loaders PUBLIC ${CMPCC_FUZZ_SANITIZERS})
if(CMPCC_PRECOMPILED_HEADERS)
  target_precompile_headers(cmpcc_fuzz_loaders PRIVATE <Eigen/Core> <Eigen/Dense> <Eigen/Geometry>
    <yaml-cpp/yaml.h> <string> <vector>)
endif()

# fuzz_<name> from targets/<source>.cpp, with extra compile definitions.
function(cmpcc_add_fuzz_target name source)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/targets/${source}.cpp)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_link_libraries(fuzz_${name} PRIVATE cmpcc_fuzz_loaders)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE
    CMPCC_FUZZ_BASE_DIRECTORY="${CMAKE_CURRENT_SOURCE_DIR}/referenced" ${ARGN})
endfunction()

cmpcc_add_fuzz_target(trajectory_csv trajectory_csv)
cmpcc_add_fuzz_target(trajectory_yaml trajectory_yaml)
cmpcc_add_fuzz_target(corridor corridor)
cmpcc_add_fuzz_target(scenario scenario)
cmpcc_add_fuzz_target(qp qp)
cmpcc_add_fuzz_target(world world)
cmpcc_add_fuzz_target(point_cloud_pcd point_cloud CMPCC_FUZZ_CLOUD_EXTENSION=".pcd")
cmpcc_add_fuzz_target(point_cloud_ply point_cloud CMPCC_FUZZ_CLOUD_EXTENSION=".ply")
cmpcc_add_fuzz_target(point_cloud_xyz point_cloud CMPCC_FUZZ_CLOUD_EXTENSION=".xyz")
