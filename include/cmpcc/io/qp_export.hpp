#pragma once
/// @file
/// Plain-text export of a standard-form QP with a solution (format: docs/qp-format.md).

#include <Eigen/Core>
#include <string>

#include "cmpcc/qp/standard_form.hpp"

namespace cmpcc::io {

struct ExportedQp {
  StandardFormQp qp;
  Eigen::VectorXd solution;  ///< x*, n entries
  double objective = 0.0;    ///< objective of x* (including StandardFormQp::constant)
};

/// Writes `data` to `path` (full double precision, `inf` / `-inf` for infinite bounds).
/// Throws std::runtime_error naming the file when it cannot be written.
void writeQp(const std::string& path, const ExportedQp& data);

/// Reads a file written by writeQp. Throws LoadError naming the file, the line and the
/// offending value on an unreadable file or any malformed or inconsistent content (including
/// sizes the file has no room for).
ExportedQp readQp(const std::string& path);

/// Same as readQp on text in memory; `source_name` stands for the file in errors.
ExportedQp parseQp(const std::string& text, const std::string& source_name);

}  // namespace cmpcc::io
