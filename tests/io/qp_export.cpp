// Round trip of the standard-form QP export, and rejection of malformed files.

#include "cmpcc/io/qp_export.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/qp/ipm_solver.hpp"
#include "qp/qp_test_utils.hpp"

namespace cmpcc {
namespace {

std::string tempPath(const std::string& name) { return std::string(CMPCC_BINARY_DIR) + "/" + name; }

TEST(QpExport, RoundTripIsExact) {
  test::Rng rng(11);
  test::CmpccOptions opt;
  opt.N = 6;
  const OcpQp qp = test::randomCmpccQp(rng, opt);
  IpmSolver solver(qp.dims);
  OcpQpSolution sol(qp.dims);
  ASSERT_EQ(solver.solve(qp, sol).status, IpmStatus::solved);
  io::ExportedQp out;
  out.qp = toStandardForm(qp);
  out.solution = stackSolution(qp, sol);
  out.objective = solver.info().objective;
  const std::string path = tempPath("qp_export_roundtrip.txt");
  io::writeQp(path, out);
  const io::ExportedQp in = io::readQp(path);
  ASSERT_EQ(in.qp.n, out.qp.n);
  ASSERT_EQ(in.qp.m, out.qp.m);
  ASSERT_EQ(in.qp.P.size(), out.qp.P.size());
  ASSERT_EQ(in.qp.A.size(), out.qp.A.size());
  for (std::size_t e = 0; e < in.qp.A.size(); ++e) {
    EXPECT_EQ(in.qp.A[e].row, out.qp.A[e].row);
    EXPECT_EQ(in.qp.A[e].col, out.qp.A[e].col);
    EXPECT_EQ(in.qp.A[e].value, out.qp.A[e].value);  // 17 digits: exact
  }
  EXPECT_EQ(in.qp.q, out.qp.q);
  EXPECT_EQ(in.qp.l, out.qp.l);  // includes -inf
  EXPECT_EQ(in.qp.u, out.qp.u);
  EXPECT_EQ(in.solution, out.solution);
  EXPECT_EQ(in.objective, out.objective);
  EXPECT_NEAR(in.qp.objective(in.solution), in.objective, 1e-9 * (1.0 + std::abs(in.objective)));
}

TEST(QpExport, MalformedFilesNameTheLine) {
  const std::string path = tempPath("qp_export_bad.txt");
  {
    std::ofstream f(path);
    f << "cmpcc_qp 1\nn 2 m 1 nnz_P 1 nnz_A 1\nconstant 0\n0 0 1.0\n1\nnope\n";
  }
  try {
    io::readQp(path);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("line 6"), std::string::npos) << msg;
    EXPECT_NE(msg.find("nope"), std::string::npos) << msg;
  }
  EXPECT_THROW(io::readQp(tempPath("does_not_exist.txt")), std::runtime_error);
}

TEST(QpExport, SizesBeyondTheFileAreErrorsNotAllocations) {
  // n = 2^31 - 1 asked for a 16 GB vector before reading a single entry.
  const std::string huge = "cmpcc_qp 1\nn 2147483647 m 0 nnz_P 0 nnz_A 0\nconstant 0\n";
  try {
    io::parseQp(huge, "huge.qp");
    FAIL() << "accepted";
  } catch (const io::LoadError& e) {
    EXPECT_EQ(e.file(), "huge.qp");
    EXPECT_EQ(e.location(), "line 3");
    EXPECT_EQ(std::string(e.what()),
              "huge.qp: line 3: the file has 0 more lines, too few for n q entries (value: "
              "'2147483647')");
  }
  // Exactly enough lines: read (n = 1, m = 0: P 0, q 1, x* 1, objective).
  const io::ExportedQp one =
      io::parseQp("cmpcc_qp 1\nn 1 m 0 nnz_P 0 nnz_A 0\nconstant 0\n2\n3\nobjective 0\n", "one.qp");
  EXPECT_EQ(one.qp.q(0), 2.0);
  EXPECT_EQ(one.solution(0), 3.0);
}

}  // namespace
}  // namespace cmpcc
