// Odometry: sampling schedule, delay, noise statistics and seeding.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmpcc/sim/odometry.hpp"

namespace {

using cmpcc::sim::Odometry;
using cmpcc::sim::OdometrySettings;
using cmpcc::sim::QuadrotorState;

// A truth whose x position equals the time, so a sample tells when it was taken.
QuadrotorState clockState(double t) {
  QuadrotorState state;
  state.position = Eigen::Vector3d(t, 0.0, 0.0);
  return state;
}

TEST(Odometry, SamplesAt400HzOnTheSimulationGrid) {
  Odometry odometry(OdometrySettings(), 0.0, clockState(0.0));
  const double dt = 1e-3;
  std::vector<double> stamps;
  for (int i = 1; i <= 10000; ++i) {
    const double t = i * dt;
    if (odometry.update(t, clockState(t))) stamps.push_back(odometry.latest().stamp);
  }
  // Due times k / 400 for k = 0..4000 all fall within (0, 10] or at 0 (taken at the first step).
  ASSERT_EQ(stamps.size(), 4001u);
  EXPECT_EQ(odometry.sampleCount(), 4001u);
  for (std::size_t k = 1; k < stamps.size(); ++k) {
    const double gap = stamps[k] - stamps[k - 1];
    // On a 1 ms grid a 2.5 ms period alternates 2 ms and 3 ms gaps.
    ASSERT_TRUE(std::abs(gap - 2e-3) < 1e-9 || std::abs(gap - 3e-3) < 1e-9) << k << " " << gap;
    const double due = static_cast<double>(k) / 400.0;
    ASSERT_GE(stamps[k], due - 1e-9);
    ASSERT_LT(stamps[k], due + dt);
  }
  EXPECT_NEAR((stamps.back() - stamps.front()) / (stamps.size() - 1), 1.0 / 400.0, 1e-6);
}

TEST(Odometry, DelayedByTheConfiguredDelay) {
  OdometrySettings settings;
  settings.delay = 0.0205;  // not a multiple of the step
  Odometry odometry(settings, 0.0, clockState(0.0));
  const double dt = 1e-3;
  for (int i = 1; i <= 5000; ++i) {
    const double t = i * dt;
    odometry.update(t, clockState(t));
    const double stamp = odometry.latest().stamp;
    EXPECT_DOUBLE_EQ(odometry.latest().position.x(), stamp) << "the sample holds its own time";
    if (t < 0.0205 + dt) {
      EXPECT_EQ(odometry.sampleCount(), 0u) << t;
      continue;
    }
    // The newest available sample is at least `delay` old, and younger than delay + period + dt.
    ASSERT_GE(t - stamp, settings.delay - 1e-9) << t;
    ASSERT_LT(t - stamp, settings.delay + 1.0 / 400.0 + dt) << t;
  }
  // Available at t = 5: samples with stamp <= 4.9795, i.e. due times k / 400 <= 4.979.
  EXPECT_EQ(odometry.sampleCount(), 1992u);
}

TEST(Odometry, NoiseHasTheConfiguredStd) {
  OdometrySettings settings;
  settings.position_noise_std = 0.02;
  settings.velocity_noise_std = 0.05;
  settings.attitude_noise_std = 0.01;
  settings.angular_velocity_noise_std = 0.1;
  settings.seed = 99;
  QuadrotorState truth;
  truth.position = Eigen::Vector3d(1.0, 2.0, 3.0);
  truth.attitude =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()));
  Odometry odometry(settings, 0.0, truth);
  const int n = 40000;
  Eigen::Matrix<double, 4, 3> sum = Eigen::Matrix<double, 4, 3>::Zero();
  Eigen::Matrix<double, 4, 3> sum_sq = Eigen::Matrix<double, 4, 3>::Zero();
  int count = 0;
  for (int i = 1; count < n; ++i) {
    const double t = i * 1e-3;
    if (!odometry.update(t, truth)) continue;
    const auto& sample = odometry.latest();
    Eigen::Matrix<double, 4, 3> error;
    error.row(0) = (sample.position - truth.position).transpose();
    error.row(1) = (sample.velocity - truth.velocity).transpose();
    const Eigen::AngleAxisd rotation(truth.attitude.inverse() * sample.attitude);
    error.row(2) = (rotation.angle() * rotation.axis()).transpose();  // body-frame small angle
    error.row(3) = (sample.angular_velocity - truth.angular_velocity).transpose();
    sum += error;
    sum_sq += error.cwiseProduct(error);
    ++count;
  }
  const Eigen::Vector4d sigma(0.02, 0.05, 0.01, 0.1);
  // 40000 independent samples: the sample std is within 0.35% (one standard error) of sigma;
  // the bound is 2% (about 6 standard errors); the mean within 5 sigma / sqrt(n).
  for (int q = 0; q < 4; ++q) {
    for (int axis = 0; axis < 3; ++axis) {
      const double mean = sum(q, axis) / n;
      const double std = std::sqrt(sum_sq(q, axis) / n - mean * mean);
      EXPECT_NEAR(std, sigma[q], 0.02 * sigma[q]) << q << " " << axis;
      EXPECT_NEAR(mean, 0.0, 5.0 * sigma[q] / std::sqrt(n)) << q << " " << axis;
    }
  }
}

TEST(Odometry, SeededNoiseIsReproducible) {
  OdometrySettings settings;
  settings.position_noise_std = 0.1;
  auto run = [&](std::uint64_t seed) {
    settings.seed = seed;
    Odometry odometry(settings, 0.0, QuadrotorState());
    std::vector<Eigen::Vector3d> samples;
    for (int i = 1; i <= 1000; ++i) {
      if (odometry.update(i * 1e-3, QuadrotorState()))
        samples.push_back(odometry.latest().position);
    }
    return samples;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(Odometry, LongStepsTakeOneSampleEach) {
  OdometrySettings settings;
  settings.delay = 0.01;
  Odometry odometry(settings, 0.0, clockState(0.0));
  // 7 ms steps cover almost three due times each; the ring buffer must not overflow.
  for (int i = 1; i <= 100; ++i) odometry.update(i * 7e-3, clockState(i * 7e-3));
  // At 700 ms the samples stamped 7 ms .. 686 ms are at least 10 ms old: 98 of them.
  EXPECT_EQ(odometry.sampleCount(), 98u);
  EXPECT_DOUBLE_EQ(odometry.latest().stamp, 98 * 7e-3);
}

TEST(OdometrySettings, Validate) {
  OdometrySettings settings;
  settings.rate = 0.0;
  EXPECT_THROW(settings.validate(), std::invalid_argument);
  settings = OdometrySettings();
  settings.delay = -0.1;
  EXPECT_THROW(Odometry(settings, 0.0, QuadrotorState()), std::invalid_argument);
}

// validate() is the table's ranges: each field just outside its range (and not finite) is named
// with its value, at its bounds it is accepted.
TEST(OdometrySettings, ValidateChecksEveryFieldOfItsTable) {
  const cmpcc::SettingFields<OdometrySettings> fields = cmpcc::sim::odometrySettingFields();
  ASSERT_EQ(fields.size(), 6u);
  EXPECT_NO_THROW(OdometrySettings().validate());
  for (const cmpcc::SettingField<OdometrySettings>& field : fields) {
    const cmpcc::SettingDescription& d = field.description;
    const std::string name = std::string("OdometrySettings.") + d.key;
    for (const double bad :
         {d.lower_open ? d.lower : d.lower - 1e-3, d.upper_open ? d.upper : d.upper * 1.001,
          std::numeric_limits<double>::quiet_NaN()}) {
      OdometrySettings settings;
      settings.*field.real = bad;
      try {
        settings.validate();
        ADD_FAILURE() << name << " = " << bad << " accepted";
      } catch (const std::invalid_argument& error) {
        EXPECT_EQ(std::string(error.what()).rfind(name + ": ", 0), 0u) << error.what();
      }
    }
    for (const double good : {d.lower_open ? d.lower + 1e-9 : d.lower, d.upper}) {
      OdometrySettings settings;
      settings.*field.real = good;
      EXPECT_NO_THROW(settings.validate()) << name << " = " << good;
    }
  }
  OdometrySettings settings;
  settings.delay = -1.0;
  EXPECT_THROW(
      {
        try {
          settings.validate();
        } catch (const std::invalid_argument& error) {
          EXPECT_STREQ(error.what(), "OdometrySettings.delay: -1 is not in [0, 10]");
          throw;
        }
      },
      std::invalid_argument);
}

}  // namespace
