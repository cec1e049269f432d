# Fails when docs/settings.md is not the output of `cmpcc settings --markdown` (its two tables are
# generated from controllerSettingsDescription(), include/cmpcc/mpc/settings_description.hpp, and
# planning::plannerSettingFields(), include/cmpcc/planning/global_planner.hpp).
# Run as a test: cmake -DCMPCC=<the cmpcc executable> -DDOC=<docs/settings.md> -P this file.
cmake_minimum_required(VERSION 3.20)
execute_process(COMMAND ${CMPCC} settings --markdown OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "`cmpcc settings --markdown` failed: ${rc}")
endif()
if(NOT EXISTS ${DOC})
  message(FATAL_ERROR "${DOC} is missing: generate it with `${CMPCC} settings --markdown > ${DOC}`")
endif()
file(READ ${DOC} written)
if(NOT generated STREQUAL written)
  message(FATAL_ERROR "${DOC} is stale (a setting's description changed): regenerate it with\n"
    "  ${CMPCC} settings --markdown > ${DOC}")
endif()
message(STATUS "${DOC} is the output of `cmpcc settings --markdown`")
