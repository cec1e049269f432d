#include "cmpcc/io/trajectory_yaml.hpp"

#include <algorithm>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/yaml_reader.hpp"
#include "trajectory_text.hpp"

namespace cmpcc::io {

namespace {

constexpr const char* kFormat = "cmpcc-trajectory";
constexpr int kVersion = 1;
// Far beyond any useful degree; keeps a corrupt file from asking for huge matrices.
constexpr std::size_t kMaxCoefficients = 32;

Trajectory parse(const YamlField& root) {
  root.requireMap();
  root.checkKeys({"format", "version", "topology", "start_time", "segments", "description"});

  const YamlField format = root.require("format");
  if (format.string() != kFormat) format.fail(std::string("expected '") + kFormat + "'");
  const YamlField version = root.require("version");
  double version_number = 0.0;
  if (!version.isScalar() ||
      parseNumber(version.node().Scalar(), version_number) != NumberParse::ok ||
      version_number != kVersion) {
    version.fail("unsupported version (this reader knows version 1)");
  }
  const YamlField topology_field = root.require("topology");
  const std::string topology_text = topology_field.string();
  TrajectoryTopology topology = TrajectoryTopology::open;
  if (topology_text == "closed") {
    topology = TrajectoryTopology::closed;
  } else if (topology_text != "open") {
    topology_field.fail("expected 'open' or 'closed'");
  }
  const double start_time = root.number("start_time", 0.0);

  const YamlField list = root.require("segments");
  list.requireSequence("a list");
  if (list.size() == 0) list.fail("no segments", "");

  std::vector<PolynomialSegment> segments;
  segments.reserve(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YamlField entry = list[k];
    entry.requireMap();
    entry.checkKeys({"duration", "x", "y", "z"});
    PolynomialSegment piece;
    const YamlField duration = entry.require("duration");
    piece.duration = duration.number();
    if (!(piece.duration > 0.0)) duration.fail("duration must be positive");
    const char* axes[3] = {"x", "y", "z"};
    std::vector<double> values[3];
    std::size_t columns = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const YamlField coefficients = entry.require(axes[axis]);
      coefficients.requireSequence("a list of coefficients");
      if (coefficients.size() == 0) coefficients.fail("no coefficients", "");
      if (coefficients.size() > kMaxCoefficients) {
        coefficients.fail(
            "too many coefficients (at most " + std::to_string(kMaxCoefficients) + ")",
            std::to_string(coefficients.size()));
      }
      for (std::size_t i = 0; i < coefficients.size(); ++i) {
        values[axis].push_back(coefficients[i].number());
      }
      columns = std::max(columns, values[axis].size());
    }
    // Axes may list different numbers of coefficients: the missing high powers are zero.
    piece.coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, columns);
    for (int axis = 0; axis < 3; ++axis) {
      for (std::size_t i = 0; i < values[axis].size(); ++i) {
        piece.coefficients(axis, static_cast<Eigen::Index>(i)) = values[axis][i];
      }
    }
    segments.push_back(std::move(piece));
  }
  try {
    return Trajectory(start_time, std::move(segments), topology);
  } catch (const std::invalid_argument& error) {
    list.fail(error.what(), "");
  }
}

}  // namespace

Trajectory parseTrajectoryYaml(const std::string& text, const std::string& source_name) {
  const YamlReader reader(text, source_name);
  return YamlReader::guard(source_name, [&] { return parse(reader.root()); });
}

Trajectory loadTrajectoryYaml(const std::string& path) {
  return parseTrajectoryYaml(trajectory_text::readFile(path), path);
}

void saveTrajectoryYaml(std::ostream& out, const Trajectory& trajectory) {
  out << "# cmpcc piecewise-polynomial trajectory (docs/formats.md). Per segment and axis the\n"
         "# coefficients are in ascending powers of the local time s in [0, duration]; m, s.\n";
  out << "format: " << kFormat << "\n";
  out << "version: " << kVersion << "\n";
  out << "topology: " << (trajectory.isClosed() ? "closed" : "open") << "\n";
  out << "start_time: " << shortestNumberText(trajectory.startTime()) << "\n";
  out << "segments:\n";
  const char* axes[3] = {"x", "y", "z"};
  for (std::size_t k = 0; k < trajectory.segmentCount(); ++k) {
    const PolynomialSegment& piece = trajectory.segment(k);
    out << "  - duration: " << shortestNumberText(piece.duration) << "\n";
    for (int axis = 0; axis < 3; ++axis) {
      out << "    " << axes[axis] << ": [";
      for (Eigen::Index i = 0; i < piece.coefficients.cols(); ++i) {
        out << (i == 0 ? "" : ", ") << shortestNumberText(piece.coefficients(axis, i));
      }
      out << "]\n";
    }
  }
}

}  // namespace cmpcc::io
