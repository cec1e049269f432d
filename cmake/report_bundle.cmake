# The report layer. Its front-end bundle (report/dist) is built by npm in the set-up script; the
# files there are embedded into the library at build time so that a report needs no files at run
# time. Owned by the report work; see docs/report.md.
cmpcc_add_layer(cmpcc_report report cmpcc_io cmpcc_sim nlohmann_json::nlohmann_json)

# The embedding step runs on every build (cheap: it compares the bundle's hashes with a stamp) so
# that a bundle built, rebuilt or removed after configuring is picked up without re-configuring.
# Without report/dist the library still builds and writeReport() says how to build the bundle.
set(CMPCC_REPORT_BUNDLE_CPP ${PROJECT_BINARY_DIR}/generated/report_bundle_data.cpp)
set(cmpcc_report_bundle_args
  -DSCRIPT=${PROJECT_SOURCE_DIR}/report/dist/report.js
  -DSTYLE=${PROJECT_SOURCE_DIR}/report/dist/report.css
  -DOUTPUT=${CMPCC_REPORT_BUNDLE_CPP}
  -P ${CMAKE_CURRENT_LIST_DIR}/embed_report_bundle.cmake)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/generated)
execute_process(COMMAND ${CMAKE_COMMAND} ${cmpcc_report_bundle_args} RESULT_VARIABLE cmpcc_report_bundle_result)
if(NOT cmpcc_report_bundle_result EQUAL 0)
  message(FATAL_ERROR "embedding report/dist failed")
endif()
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/report/dist/report.js)
  message(STATUS "report bundle not built (report/dist missing): `cmpcc report` will ask for scripts/setup.sh")
endif()
# What the tests expect of this build (tests/report/report_bundle.cpp asserts it): ON, the bundle
# is embedded and equal to report/dist byte for byte; OFF, the build has none and says how to get
# one. AUTO: ON exactly when report/dist/report.js exists now, at configure time (scripts/setup.sh
# builds it before configuring); re-configure after building or removing it.
set(CMPCC_REPORT_BUNDLE AUTO CACHE STRING "Report bundle expected in this build: AUTO, ON or OFF")
set_property(CACHE CMPCC_REPORT_BUNDLE PROPERTY STRINGS AUTO ON OFF)
if(CMPCC_REPORT_BUNDLE STREQUAL "AUTO")
  if(EXISTS ${PROJECT_SOURCE_DIR}/report/dist/report.js)
    set(CMPCC_REPORT_BUNDLE_EXPECTED 1)
  else()
    set(CMPCC_REPORT_BUNDLE_EXPECTED 0)
  endif()
elseif(CMPCC_REPORT_BUNDLE)
  set(CMPCC_REPORT_BUNDLE_EXPECTED 1)
else()
  set(CMPCC_REPORT_BUNDLE_EXPECTED 0)
endif()
message(STATUS "report bundle expected in this build: ${CMPCC_REPORT_BUNDLE_EXPECTED} (CMPCC_REPORT_BUNDLE=${CMPCC_REPORT_BUNDLE})")
add_custom_target(cmpcc_report_bundle
  COMMAND ${CMAKE_COMMAND} ${cmpcc_report_bundle_args}
  BYPRODUCTS ${CMPCC_REPORT_BUNDLE_CPP}
  VERBATIM)
target_sources(cmpcc_report PRIVATE ${CMPCC_REPORT_BUNDLE_CPP})
add_dependencies(cmpcc_report cmpcc_report_bundle)
