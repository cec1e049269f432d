#pragma once
// Checks that a loader call throws one LoadError naming the file, the place and the value.

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "cmpcc/io/load_error.hpp"

namespace cmpcc::test {

inline void expectLoadError(const std::function<void()>& load, const std::string& file,
                            const std::string& location_part, const std::string& message_part,
                            const std::string& value) {
  try {
    load();
    ADD_FAILURE() << "no LoadError; expected '" << message_part << "' at " << location_part;
  } catch (const io::LoadError& error) {
    const std::string what = error.what();
    EXPECT_EQ(error.file(), file) << what;
    EXPECT_NE(error.location().find(location_part), std::string::npos)
        << "location '" << error.location() << "' lacks '" << location_part << "': " << what;
    EXPECT_NE(what.find(message_part), std::string::npos) << what;
    EXPECT_EQ(error.value(), value) << what;
  }
}

}  // namespace cmpcc::test
