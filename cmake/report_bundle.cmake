# The report layer. Its front-end bundle (report/dist) is built by npm in the set-up script; the
# files there are embedded into the library at build time so that a report needs no files at run
# time. Owned by the report work; see docs/report.md.
file(GLOB_RECURSE CMPCC_REPORT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/report/*.cpp)
if(CMPCC_REPORT_SOURCES)
  add_library(cmpcc_report ${CMPCC_REPORT_SOURCES})
  target_link_libraries(cmpcc_report PUBLIC cmpcc_core PRIVATE nlohmann_json::nlohmann_json)
else()
  add_library(cmpcc_report INTERFACE)
  target_link_libraries(cmpcc_report INTERFACE cmpcc_core)
endif()
