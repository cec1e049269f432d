# The Python package `cmpcc` (docs/python.md): the extension module cmpcc._cmpcc and the pure
# Python files, assembled in <build>/python/cmpcc so that PYTHONPATH=<build>/python (or the .pth
# file scripts/setup.sh writes) makes `import cmpcc` work.
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(CMPCC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/cmpcc)
# NO_EXTRAS: no link-time optimisation (it doubles the link time for a module whose hot loops
# are in the static libraries anyway).
pybind11_add_module(cmpcc_python MODULE NO_EXTRAS src/module.cpp src/run_bindings.cpp)
set_target_properties(cmpcc_python PROPERTIES OUTPUT_NAME _cmpcc
  LIBRARY_OUTPUT_DIRECTORY ${CMPCC_PYTHON_PACKAGE_DIR} CXX_VISIBILITY_PRESET hidden)
target_link_libraries(cmpcc_python PRIVATE cmpcc_core cmpcc_io cmpcc_sim cmpcc_scenario
  cmpcc_report cmpcc_run)

file(GLOB CMPCC_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmpcc/*.py)
set(copied "")
foreach(source ${CMPCC_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${CMPCC_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${source} ${CMPCC_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${source} COMMENT "python/cmpcc/${name}")
  list(APPEND copied ${CMPCC_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(cmpcc_python_files ALL DEPENDS ${copied})
add_dependencies(cmpcc_python cmpcc_python_files)

if(CMPCC_BUILD_TESTS)
  # tests/python with the same interpreter; the CLI binary for the byte-for-byte comparisons.
  add_test(NAME python_package
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  # 14 s measured
  set_tests_properties(python_package PROPERTIES LABELS "python;slow" TIMEOUT 180
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CMPCC_CLI=$<TARGET_FILE:cmpcc_cli>;PYTHONDONTWRITEBYTECODE=1;CMPCC_PYTEST_STRICT=1")
endif()
