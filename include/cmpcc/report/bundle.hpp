#pragma once
/// @file
/// The report's front-end (JavaScript and CSS built from report/ by `npm run build`), embedded
/// into the library at build time so that writing a report needs no files beside the run.

#include <string>

namespace cmpcc::report {

/// Minified front-end code, inlined verbatim into every report.html.
struct Bundle {
  std::string script;  ///< report/dist/report.js
  std::string style;   ///< report/dist/report.css
};

/// True when report/dist existed when the library was built.
bool embeddedBundleAvailable();

/// The bundle embedded at build time. Throws std::runtime_error("report bundle not built: run
/// scripts/setup.sh ...") when the library was built without report/dist.
const Bundle& embeddedBundle();

}  // namespace cmpcc::report
