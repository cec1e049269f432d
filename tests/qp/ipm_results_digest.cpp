// The solver's results bit for bit: a digest of every number the solves below return (each
// solution field and IpmInfo, timing aside) on a fixed set of problems that takes every path of
// the kernel (fixed-size chain and general, dynamic-size, hard and soft rows, cold, warm and
// capped solves, an infeasible problem) and the controller's solutions on the built-in lap.
//
// Refactors of the solver must leave it unchanged (issue 11: "no change of results"); a change
// of the numerics that is meant changes it, and the failure prints the new digest to put here,
// with the reason in the commit. Portable builds agree bit for bit (IEEE arithmetic, Eigen's
// SSE2 paths fixed at compile time); a -march=native build fuses multiply-adds and is skipped.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cmpcc/qp/ipm_solver.hpp"
#include "cmpcc/run/perfect_tracking.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "qp/qp_test_utils.hpp"

namespace cmpcc {
namespace {

/// FNV-1a over the bit patterns: any change of any number, even of the sign of a zero, shows.
class Digest {
 public:
  void add(double value) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    add(bits);
  }
  void add(std::uint64_t bits) {
    for (int byte = 0; byte < 8; ++byte) {
      hash_ ^= (bits >> (8 * byte)) & 0xffu;
      hash_ *= 0x100000001b3u;
    }
  }
  void add(const Eigen::VectorXd& v) {
    add(static_cast<std::uint64_t>(v.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i) add(v(i));
  }
  void add(const std::vector<Eigen::VectorXd>& field) {
    for (const Eigen::VectorXd& v : field) add(v);
  }
  void add(const OcpQpSolution& s) {
    for (const auto* field : {&s.x, &s.u, &s.pi, &s.lam_lbx, &s.lam_ubx, &s.lam_lbu, &s.lam_ubu,
                              &s.lam_lg, &s.lam_ug, &s.sl, &s.su, &s.nu_sl, &s.nu_su}) {
      add(*field);
    }
  }
  void add(const IpmInfo& info) {
    add(static_cast<std::uint64_t>(info.status));
    add(static_cast<std::uint64_t>(info.iterations));
    add(info.res_stationarity);
    add(info.res_equality);
    add(info.res_inequality);
    add(info.res_complementarity);
    add(info.objective);
    add(static_cast<std::uint64_t>(info.cold_retried));
    add(static_cast<std::uint64_t>(info.integrator_chain));
  }
  std::string hex() const {
    char text[19];
    std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325u;
};

/// Solves `qp` with `settings` from `solution` (its warm start when settings.warm_start) and adds
/// the result to the digest.
void solveInto(Digest& digest, const OcpQp& qp, const IpmSettings& settings,
               OcpQpSolution& solution) {
  IpmSolver solver(qp.dims, settings);
  const IpmInfo info = solver.solve(qp, solution);
  digest.add(info);
  digest.add(solution);
}

std::string solverDigest() {
  Digest digest;
  test::Rng rng(20261224);
  for (int trial = 0; trial < 6; ++trial) {
    test::CmpccOptions options;
    options.N = trial < 4 ? 20 : 40;
    options.soft = trial % 2 == 0;
    OcpQp qp = test::randomCmpccQp(rng, options);
    for (const bool chain : {true, false}) {
      IpmSettings settings;
      settings.use_integrator_chain = chain;
      OcpQpSolution solution(qp.dims);
      solveInto(digest, qp, settings, solution);
      // The next problem of a receding horizon, roughly: the same structure, moved costs.
      OcpQp moved = qp;
      for (int k = 1; k <= qp.dims.N; ++k) moved.q[k] += rng.vector(12, -0.05, 0.05);
      IpmSettings warm = settings;
      warm.warm_start = true;
      solveInto(digest, moved, warm, solution);
      IpmSettings capped = settings;
      capped.max_iterations = 2;
      OcpQpSolution capped_solution(qp.dims);
      solveInto(digest, qp, capped, capped_solution);
    }
  }
  for (int trial = 0; trial < 4; ++trial) {
    const OcpQp qp = test::randomGeneralQp(rng, 8, trial % 2 == 0);
    OcpQpSolution solution(qp.dims);
    solveInto(digest, qp, IpmSettings(), solution);
  }
  // Infeasible by inspection: a box whose lower bound is above its upper bound.
  {
    test::CmpccOptions options;
    options.N = 10;
    OcpQp qp = test::randomCmpccQp(rng, options);
    qp.lbx[3](0) = qp.ubx[3](0) + 1.0;
    OcpQpSolution solution(qp.dims);
    solveInto(digest, qp, IpmSettings(), solution);
  }
  return digest.hex();
}

std::string controllerDigest() {
  Digest digest;
  ControllerSettings settings;
  run::perfectTrackingLoop(scenario::figureEightReference(), scenario::figureEightCorridor(),
                           settings, 60, [&](int, const CmpccController& controller, double) {
                             digest.add(controller.lastSolution());
                             digest.add(controller.lastStep().solver);
                           });
  return digest.hex();
}

#ifdef CMPCC_NATIVE_ARCH_BUILD
constexpr bool kPortableBuild = false;
#else
constexpr bool kPortableBuild = true;
#endif

constexpr const char* kSolverDigest = "0xf0c144aa61f00e24";
constexpr const char* kControllerDigest = "0x9a3abde26491770b";

TEST(IpmResultsDigest, SolverResultsAreUnchangedBitForBit) {
  if (!kPortableBuild) GTEST_SKIP() << "-march=native rounds differently (fused multiply-adds)";
  EXPECT_EQ(solverDigest(), kSolverDigest)
      << "the solver's results changed; if that is meant, put the new digest in kSolverDigest";
}

TEST(IpmResultsDigest, ControllerSolutionsOnTheLapAreUnchangedBitForBit) {
  if (!kPortableBuild) GTEST_SKIP() << "-march=native rounds differently (fused multiply-adds)";
  EXPECT_EQ(controllerDigest(), kControllerDigest)
      << "the lap's solutions changed; if that is meant, put the new digest in kControllerDigest";
}

TEST(IpmResultsDigest, TheDigestSeesOneBit) {
  Digest a, b;
  a.add(0.0);
  b.add(-0.0);
  EXPECT_NE(a.hex(), b.hex());
  Digest c, d;
  c.add(1.0);
  d.add(std::nextafter(1.0, 2.0));
  EXPECT_NE(c.hex(), d.hex());
}

}  // namespace
}  // namespace cmpcc
