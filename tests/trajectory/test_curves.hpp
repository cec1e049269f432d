#pragma once
// Reference curves shared by the trajectory tests: the example lap (figure-eight) in closed form,
// a builder of quintic Hermite trajectories from any closed-form curve, and a hairpin.

#include <cmath>
#include <functional>
#include <vector>

#include "cmpcc/trajectory/interpolation.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::test {

/// The example lap: p(t) = (4 sin wt, 2 sin 2wt, 1.5 + 0.5 cos wt), w = 2 pi / 20. It crosses
/// itself over (0, 0) at t = 0 (height 2.0) and t = 10 (height 1.0).
struct FigureEight {
  static constexpr double kPi = 3.14159265358979323846;
  static constexpr double kLap = 20.0;
  static constexpr double kW = 2.0 * kPi / kLap;

  static TrajectorySample at(double t) {
    const double w = kW;
    const double c1 = std::cos(w * t), s1 = std::sin(w * t);
    const double c2 = std::cos(2 * w * t), s2 = std::sin(2 * w * t);
    TrajectorySample s;
    s.position = {4 * s1, 2 * s2, 1.5 + 0.5 * c1};
    s.velocity = {4 * w * c1, 4 * w * c2, -0.5 * w * s1};
    s.acceleration = {-4 * w * w * s1, -8 * w * w * s2, -0.5 * w * w * c1};
    s.jerk = {-4 * w * w * w * c1, -16 * w * w * w * c2, 0.5 * w * w * w * s1};
    return s;
  }
};

/// Quintic Hermite pieces between knots t_k = start + k * span / pieces, matching p, p', p'' of
/// `curve` there. Closed: the last knot takes the first knot's values so the lap joins exactly.
inline Trajectory hermiteTrajectory(const std::function<TrajectorySample(double)>& curve,
                                    double start, double span, int pieces,
                                    TrajectoryTopology topology) {
  std::vector<TrajectorySample> knots;
  for (int k = 0; k <= pieces; ++k) {
    const bool seam = topology == TrajectoryTopology::closed && k == pieces;
    knots.push_back(curve(seam ? start : start + span * k / pieces));
  }
  std::vector<PolynomialSegment> segments;
  for (int k = 0; k < pieces; ++k) {
    const double t0 = start + span * k / pieces;
    const double t1 = start + span * (k + 1) / pieces;
    const TrajectorySample& a = knots[k];
    const TrajectorySample& b = knots[k + 1];
    segments.push_back(quinticHermiteSegment(t1 - t0, a.position, a.velocity, a.acceleration,
                                             b.position, b.velocity, b.acceleration));
  }
  return Trajectory(start, std::move(segments), topology);
}

inline Trajectory figureEightTrajectory(int pieces = 80) {
  return hermiteTrajectory(&FigureEight::at, 0.0, FigureEight::kLap, pieces,
                           TrajectoryTopology::closed);
}

/// Two parallel legs 0.3 m apart joined by a half-circle U-turn (radius 0.15 m), at 1 m/s:
/// leg A from (0, 0, 1) to (2, 0, 1) for t in [0, 2], the U-turn around (2, 0.15, 1) for
/// t in [2, 2 + 0.15 pi], leg B back to (0, 0.3, 1). Open.
/// 4 m along x in 4 s, rest to rest, as a cubic spline through 9 samples of the minimum-jerk
/// motion (a user's sampled trajectory): the not-a-knot spline starts at -0.096 m/s, so the path
/// first backs up by 6 mm (to x = -0.006 m at t = 0.12 s) and is back at x = 0 at t = 0.25 s.
inline Trajectory backingStartTrajectory() {
  TrajectorySamples samples;
  for (int i = 0; i <= 8; ++i) {
    const double t = 0.5 * i;
    const double s = t / 4.0;
    samples.times.push_back(t);
    samples.positions.emplace_back(4.0 * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s), 0.0, 1.0);
  }
  return fitSamples(samples, TrajectoryTopology::open);
}

struct Hairpin {
  static constexpr double kPi = 3.14159265358979323846;
  static constexpr double kLeg = 2.0;
  static constexpr double kRadius = 0.15;
  static constexpr double kTurn = kPi * kRadius;  // s at 1 m/s
  static constexpr double kEnd = 2 * kLeg + kTurn;

  static TrajectorySample at(double t) {
    TrajectorySample s;
    if (t <= kLeg) {
      s.position = {t, 0.0, 1.0};
      s.velocity = {1.0, 0.0, 0.0};
    } else if (t <= kLeg + kTurn) {
      const double angle = (t - kLeg) / kRadius;  // from straight down, counter-clockwise
      s.position = {kLeg + kRadius * std::sin(angle), kRadius - kRadius * std::cos(angle), 1.0};
      s.velocity = {std::cos(angle), std::sin(angle), 0.0};
      s.acceleration = {-std::sin(angle) / kRadius, std::cos(angle) / kRadius, 0.0};
    } else {
      s.position = {kLeg - (t - kLeg - kTurn), 2 * kRadius, 1.0};
      s.velocity = {-1.0, 0.0, 0.0};
    }
    return s;
  }

  static Trajectory trajectory() {
    std::vector<PolynomialSegment> segments;
    auto line = [](const TrajectorySample& from, double duration) {
      PolynomialSegment piece;
      piece.duration = duration;
      piece.coefficients.resize(3, 2);
      piece.coefficients << from.position, from.velocity;
      return piece;
    };
    segments.push_back(line(at(0.0), kLeg));
    constexpr int kTurnPieces = 8;
    for (int k = 0; k < kTurnPieces; ++k) {
      const double t0 = kLeg + kTurn * k / kTurnPieces;
      const double t1 = kLeg + kTurn * (k + 1) / kTurnPieces;
      // Evaluate the arc formula at both knots (not the legs' one-sided values).
      auto arc = [](double t) {
        const double angle = (t - kLeg) / kRadius;
        TrajectorySample s;
        s.position = {kLeg + kRadius * std::sin(angle), kRadius - kRadius * std::cos(angle), 1.0};
        s.velocity = {std::cos(angle), std::sin(angle), 0.0};
        s.acceleration = {-std::sin(angle) / kRadius, std::cos(angle) / kRadius, 0.0};
        return s;
      };
      const TrajectorySample a = arc(t0);
      const TrajectorySample b = arc(t1);
      segments.push_back(quinticHermiteSegment(t1 - t0, a.position, a.velocity, a.acceleration,
                                               b.position, b.velocity, b.acceleration));
    }
    TrajectorySample leg_b;
    leg_b.position = {kLeg, 2 * kRadius, 1.0};
    leg_b.velocity = {-1.0, 0.0, 0.0};
    segments.push_back(line(leg_b, kLeg));
    return Trajectory(0.0, std::move(segments), TrajectoryTopology::open);
  }
};

}  // namespace cmpcc::test
