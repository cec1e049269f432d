#pragma once
// Prints a measured value next to the bound a test asserts on it, so that re-measuring after a
// change is one run of the test executable (e.g. build/tests/test_sim_flight_run, or
// `ctest --test-dir build -R FlightRun -V`): every line reads "measured NAME = VALUE (bound ...)".

#include <cstdio>
#include <string>

namespace cmpcc::test {

inline void printMeasured(const std::string& name, double value, const char* relation,
                          double bound) {
  std::printf("[ measured ] %s = %.6g (%s %.6g)\n", name.c_str(), value, relation, bound);
  std::fflush(stdout);
}

}  // namespace cmpcc::test

/// EXPECT_LT / EXPECT_LE / EXPECT_GT that also print the measured value and its bound.
#define CMPCC_EXPECT_MEASURED_LT(name, value, bound)                     \
  do {                                                                   \
    const double cmpcc_value_ = (value);                                 \
    const double cmpcc_bound_ = (bound);                                 \
    ::cmpcc::test::printMeasured(name, cmpcc_value_, "<", cmpcc_bound_); \
    EXPECT_LT(cmpcc_value_, cmpcc_bound_) << (name);                     \
  } while (false)
#define CMPCC_EXPECT_MEASURED_GT(name, value, bound)                     \
  do {                                                                   \
    const double cmpcc_value_ = (value);                                 \
    const double cmpcc_bound_ = (bound);                                 \
    ::cmpcc::test::printMeasured(name, cmpcc_value_, ">", cmpcc_bound_); \
    EXPECT_GT(cmpcc_value_, cmpcc_bound_) << (name);                     \
  } while (false)
