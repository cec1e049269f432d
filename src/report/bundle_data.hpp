#pragma once
// The embedded front-end, defined in the .cpp that cmake/embed_report_bundle.cmake generates
// from report/dist at build time. Each text is a null-terminated list of chunks (compilers limit
// the length of one string literal) and its total length in bytes.

#include <cstddef>

namespace cmpcc::report::detail {

extern const bool kBundleBuilt;
extern const char* const kScriptChunks[];
extern const std::size_t kScriptSize;
extern const char* const kStyleChunks[];
extern const std::size_t kStyleSize;

}  // namespace cmpcc::report::detail
