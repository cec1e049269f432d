#pragma once
/// @file
/// Text made safe for HTML element content and attribute values: & < > " ' as entities.

#include <string>

namespace cmpcc::report {

std::string escapeHtml(const std::string& text);

}  // namespace cmpcc::report
