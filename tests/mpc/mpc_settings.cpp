#include "cmpcc/mpc/mpc_settings.hpp"

#include <gtest/gtest.h>

#include <string>

namespace cmpcc {
namespace {

TEST(MpcSettings, DefaultsAreTheAuthorsShippedValuesOrDocumentedOnesAndValid) {
  const MpcSettings settings;
  EXPECT_NO_THROW(settings.validate());
  EXPECT_EQ(settings.horizon, 20);
  EXPECT_DOUBLE_EQ(settings.dt, 0.05);
  EXPECT_DOUBLE_EQ(settings.progress_weight, 0.005);
  // Ours, not the authors' 1: room to make up a lag towards the reference's clock
  // (docs/decisions.md, "Progress").
  EXPECT_DOUBLE_EQ(settings.progress_rate_max, 1.1);
  EXPECT_DOUBLE_EQ(settings.clock_weight, 0.5);
  EXPECT_DOUBLE_EQ(settings.progress_rate_weight, 0.1);
  EXPECT_DOUBLE_EQ(settings.tube_margin, 0.05);
  EXPECT_DOUBLE_EQ(settings.progress_rate_min, -0.1);
  EXPECT_DOUBLE_EQ(settings.jerk_limit.x(), 8.0);
  EXPECT_DOUBLE_EQ(settings.progress_jerk_limit, 15.0);
}

TEST(MpcSettings, ValidateNamesTheBadField) {
  MpcSettings settings;
  settings.horizon = 4;
  try {
    settings.validate();
    FAIL() << "horizon 4 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("horizon"), std::string::npos);
  }
  settings = MpcSettings{};
  settings.acceleration_limit.y() = -1.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  settings = MpcSettings{};
  settings.progress_rate_max = settings.progress_rate_min;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  settings = MpcSettings{};
  settings.dt = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(settings.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace cmpcc
