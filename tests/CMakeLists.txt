find_package(GTest REQUIRED)
find_package(ALGLIB REQUIRED)
include(GoogleTest)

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
    target_link_libraries(${target} PRIVATE cmpcc_core cmpcc_io cmpcc_sim cmpcc_scenario cmpcc_run cmpcc_report
      nlohmann_json::nlohmann_json yaml-cpp ${ALGLIB_LIB} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${target} PRIVATE
      CMPCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CMPCC_BINARY_DIR="${PROJECT_BINARY_DIR}"
      CMPCC_EXECUTABLE="$<TARGET_FILE:cmpcc_cli>" CMPCC_PROJECT_VERSION="${PROJECT_VERSION}"
      CMPCC_REPORT_BUNDLE_EXPECTED=${CMPCC_REPORT_BUNDLE_EXPECTED})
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

# ---- mutation checks (tests/mutation, docs/testing.md) --------------------------------------------
# mutation_table (a second or two): every mutation of tests/mutation/mutations.txt still applies
# to its file and every test it lists still exists. mutation_short: the short set, run on an
# incremental scratch copy in mutation/ of this build folder (one mutated line, only the listed
# test executables rebuilt, only the listed tests run); it takes both cores while it builds.
if(NOT CMPCC_SANITIZE)
  find_program(CMPCC_BASH bash REQUIRED)
  add_test(NAME mutation_table
    COMMAND ${CMPCC_LINT_PYTHON} ${PROJECT_SOURCE_DIR}/tests/mutation/check_table.py
      --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR})
  set_tests_properties(mutation_table PROPERTIES LABELS mutation-table TIMEOUT 120)
  add_test(NAME mutation_short
    COMMAND ${CMPCC_BASH} ${PROJECT_SOURCE_DIR}/tests/mutation/run_mutations.sh --short --jobs 2)
  set_tests_properties(mutation_short PROPERTIES LABELS "mutation;slow" TIMEOUT 2400 PROCESSORS 2
    ENVIRONMENT "CMPCC_MUTATION_DIR=${PROJECT_BINARY_DIR}/mutation")
endif()
