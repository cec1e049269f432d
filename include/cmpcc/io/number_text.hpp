#pragma once
/// @file
/// Numbers as text in the files, commands and messages the loaders, scenarios and runs write.

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::io {

/// cmpcc::shortestNumberText (core/number_text.hpp): the shortest text that reads back as the
/// same double, a negative zero written as 0.
using cmpcc::shortestNumberText;

}  // namespace cmpcc::io
