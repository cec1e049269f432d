#pragma once
// The Markdown table of every cmpcc_node parameter, generated from the settings description and
// the node's own table: docs/ros.md carries it between markers, and a test fails when it is stale
// (`cmpcc_node --parameter-table` prints it).

#include <string>

namespace cmpcc_ros {

std::string parameterTableMarkdown();

}  // namespace cmpcc_ros
