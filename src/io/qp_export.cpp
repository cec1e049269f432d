#include "cmpcc/io/qp_export.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/text_file.hpp"

namespace cmpcc::io {
namespace {

// 17 significant digits (%.17g), the notation QP exports have always had; inf and -inf.
std::string number(double v) { return fullPrecisionNumberText(v); }

/// Line-oriented reader of text in memory that names the source and line in every error.
class Reader {
 public:
  Reader(const std::string& text, const std::string& source) : source_(source), in_(text) {
    for (const char c : text) lines_left_ += c == '\n' ? 1 : 0;
    if (!text.empty() && text.back() != '\n') ++lines_left_;
  }
  std::istringstream next(const std::string& what) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      --lines_left_;
      if (!line.empty() && line[0] != '#') return std::istringstream(line);
    }
    fail("unexpected end of file, expected " + what);
  }
  /// Every entry takes a line: a size beyond the lines not read yet is a corrupt header, and is
  /// not allocated.
  void requireLines(int count, const std::string& what) const {
    if (count > lines_left_) {
      fail("the file has " + std::to_string(lines_left_) + " more lines, too few for " + what,
           std::to_string(count));
    }
  }
  [[noreturn]] void fail(const std::string& msg, const std::string& value = {}) const {
    throw LoadError(source_, "line " + std::to_string(line_), msg, value);
  }
  double number(std::istringstream& s, const std::string& what) {
    std::string token;
    if (!(s >> token)) fail("missing " + what);
    // The writer's spellings of the unbounded sides only; every other number finite.
    if (token == "inf") return std::numeric_limits<double>::infinity();
    if (token == "-inf") return -std::numeric_limits<double>::infinity();
    double v = 0.0;
    if (parseNumber(token, v) != NumberParse::ok) fail("bad " + what + " '" + token + "'", token);
    return v;
  }
  int integer(std::istringstream& s, const std::string& what, int lo, int hi) {
    const double v = number(s, what);
    if (v != std::floor(v) || v < lo || v > hi) {
      fail(what + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
           shortestNumberText(v));
    }
    return static_cast<int>(v);
  }
  void expectKeyword(std::istringstream& s, const std::string& keyword) {
    std::string token;
    if (!(s >> token) || token != keyword) {
      fail("expected '" + keyword + "', found '" + token + "'", token);
    }
  }

 private:
  std::string source_;
  std::istringstream in_;
  int line_ = 0;
  long lines_left_ = 0;
};

}  // namespace

void writeQp(const std::string& path, const ExportedQp& data) {
  const StandardFormQp& qp = data.qp;
  std::ostringstream out;
  out << "# cmpcc standard-form QP: min 1/2 x'Px + q'x + constant s.t. l <= Ax <= u\n";
  out << "cmpcc_qp 1\n";
  out << "n " << qp.n << " m " << qp.m << " nnz_P " << qp.P.size() << " nnz_A " << qp.A.size()
      << "\n";
  out << "constant " << number(qp.constant) << "\n";
  out << "# P upper triangle: row col value\n";
  for (const Triplet& t : qp.P) out << t.row << ' ' << t.col << ' ' << number(t.value) << '\n';
  out << "# q\n";
  for (int i = 0; i < qp.n; ++i) out << number(qp.q(i)) << '\n';
  out << "# A: row col value\n";
  for (const Triplet& t : qp.A) out << t.row << ' ' << t.col << ' ' << number(t.value) << '\n';
  out << "# l u\n";
  for (int i = 0; i < qp.m; ++i) {
    out << number(qp.l(i)) << ' ' << number(qp.u(i)) << '\n';
  }
  out << "# x*\n";
  for (int i = 0; i < data.solution.size(); ++i) out << number(data.solution(i)) << '\n';
  out << "objective " << number(data.objective) << "\n";
  std::ofstream file(path);
  if (!file) throw std::runtime_error("qp file " + path + ": cannot open for writing");
  file << out.str();
  if (!file) throw std::runtime_error("qp file " + path + ": write failed");
}

ExportedQp readQp(const std::string& path) { return parseQp(readTextFile(path), path); }

ExportedQp parseQp(const std::string& text, const std::string& source_name) {
  Reader r(text, source_name);
  ExportedQp data;
  StandardFormQp& qp = data.qp;
  {
    auto s = r.next("header");
    r.expectKeyword(s, "cmpcc_qp");
    r.integer(s, "format version", 1, 1);
  }
  int nnzP = 0, nnzA = 0;
  {
    auto s = r.next("sizes");
    const int big = std::numeric_limits<int>::max();
    r.expectKeyword(s, "n");
    qp.n = r.integer(s, "n", 0, big);
    r.expectKeyword(s, "m");
    qp.m = r.integer(s, "m", 0, big);
    r.expectKeyword(s, "nnz_P");
    nnzP = r.integer(s, "nnz_P", 0, big);
    r.expectKeyword(s, "nnz_A");
    nnzA = r.integer(s, "nnz_A", 0, big);
  }
  {
    auto s = r.next("constant");
    r.expectKeyword(s, "constant");
    qp.constant = r.number(s, "constant");
  }
  for (int e = 0; e < nnzP; ++e) {
    auto s = r.next("P entry");
    Triplet t;
    t.row = r.integer(s, "P row", 0, qp.n - 1);
    t.col = r.integer(s, "P column", t.row, qp.n - 1);
    t.value = r.number(s, "P value");
    qp.P.push_back(t);
  }
  r.requireLines(qp.n, "n q entries");
  qp.q.resize(qp.n);
  for (int i = 0; i < qp.n; ++i) {
    auto s = r.next("q entry");
    qp.q(i) = r.number(s, "q value");
  }
  for (int e = 0; e < nnzA; ++e) {
    auto s = r.next("A entry");
    Triplet t;
    t.row = r.integer(s, "A row", 0, qp.m - 1);
    t.col = r.integer(s, "A column", 0, qp.n - 1);
    t.value = r.number(s, "A value");
    qp.A.push_back(t);
  }
  r.requireLines(qp.m, "m bounds");
  qp.l.resize(qp.m);
  qp.u.resize(qp.m);
  for (int i = 0; i < qp.m; ++i) {
    auto s = r.next("bounds");
    qp.l(i) = r.number(s, "lower bound");
    qp.u(i) = r.number(s, "upper bound");
    if (qp.l(i) > qp.u(i)) r.fail("lower bound above upper bound in row " + std::to_string(i));
  }
  r.requireLines(qp.n, "n solution entries");
  data.solution.resize(qp.n);
  for (int i = 0; i < qp.n; ++i) {
    auto s = r.next("solution entry");
    data.solution(i) = r.number(s, "solution value");
  }
  {
    auto s = r.next("objective");
    r.expectKeyword(s, "objective");
    data.objective = r.number(s, "objective");
  }
  return data;
}

}  // namespace cmpcc::io
