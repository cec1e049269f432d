#include "cmpcc/io/trajectory_yaml.hpp"
#include "cmpcc/io/number_text.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <ostream>
#include <set>
#include <stdexcept>
#include <vector>

#include "cmpcc/io/load_error.hpp"
#include "trajectory_text.hpp"

namespace cmpcc::io {

namespace {

using trajectory_text::NumberStatus;

constexpr const char* kFormat = "cmpcc-trajectory";
constexpr int kVersion = 1;
// Far beyond any useful degree; keeps a corrupt file from asking for huge matrices.
constexpr std::size_t kMaxCoefficients = 32;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                         const std::string& message, const std::string& value = {}) const {
    std::string location = field;
    if (node.IsDefined() && node.Mark().line >= 0) {
      location = "line " + std::to_string(node.Mark().line + 1) + ", " + field;
    }
    throw LoadError(file_, location, message, value);
  }

  std::string describe(const YAML::Node& node) const {
    if (node.IsScalar()) return node.Scalar();
    if (node.IsSequence()) return "a list";
    if (node.IsMap()) return "a mapping";
    return "null";
  }

  /// Rejects keys other than `allowed`, so that a misspelt field is not silently ignored.
  void onlyFields(const YAML::Node& map, const std::string& prefix,
                  const std::set<std::string>& allowed) const {
    for (auto entry = map.begin(); entry != map.end(); ++entry) {
      const std::string key = entry->first.IsScalar() ? entry->first.Scalar() : "?";
      if (allowed.count(key) == 0) {
        fail(entry->first, prefix + key, "unknown field", key);
      }
    }
  }

  YAML::Node require(const YAML::Node& map, const std::string& key,
                     const std::string& field) const {
    const YAML::Node child = map[key];
    if (!child.IsDefined() || child.IsNull()) fail(map, field, "missing field");
    return child;
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a number", describe(node));
    double value = 0.0;
    switch (trajectory_text::parseNumber(node.Scalar(), value)) {
      case NumberStatus::ok:
        return value;
      case NumberStatus::not_finite:
        fail(node, field, "number is not finite", node.Scalar());
      case NumberStatus::not_a_number:
        break;
    }
    fail(node, field, "expected a number", node.Scalar());
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a string", describe(node));
    return node.Scalar();
  }

 private:
  std::string file_;
};

Trajectory parse(const YAML::Node& root, const std::string& file) {
  const Reader reader(file);
  if (root.IsNull() || !root.IsDefined()) throw LoadError(file, "", "file is empty");
  if (!root.IsMap()) reader.fail(root, "document", "expected a mapping at the top level");
  reader.onlyFields(root, "",
                    {"format", "version", "topology", "start_time", "segments", "description"});

  const YAML::Node format = reader.require(root, "format", "format");
  if (reader.text(format, "format") != kFormat) {
    reader.fail(format, "format", std::string("expected '") + kFormat + "'", format.Scalar());
  }
  const YAML::Node version = reader.require(root, "version", "version");
  double version_number = 0.0;
  if (!version.IsScalar() ||
      trajectory_text::parseNumber(version.Scalar(), version_number) != NumberStatus::ok ||
      version_number != kVersion) {
    reader.fail(version, "version", "unsupported version (this reader knows version 1)",
                reader.describe(version));
  }
  const YAML::Node topology_node = reader.require(root, "topology", "topology");
  const std::string topology_text = reader.text(topology_node, "topology");
  TrajectoryTopology topology = TrajectoryTopology::open;
  if (topology_text == "closed") {
    topology = TrajectoryTopology::closed;
  } else if (topology_text != "open") {
    reader.fail(topology_node, "topology", "expected 'open' or 'closed'", topology_text);
  }
  double start_time = 0.0;
  if (root["start_time"].IsDefined()) {
    start_time = reader.number(root["start_time"], "start_time");
  }

  const YAML::Node list = reader.require(root, "segments", "segments");
  if (!list.IsSequence()) reader.fail(list, "segments", "expected a list", reader.describe(list));
  if (list.size() == 0) reader.fail(list, "segments", "no segments");

  std::vector<PolynomialSegment> segments;
  segments.reserve(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YAML::Node entry = list[k];
    const std::string name = "segments[" + std::to_string(k) + "]";
    if (!entry.IsMap()) reader.fail(entry, name, "expected a mapping", reader.describe(entry));
    reader.onlyFields(entry, name + ".", {"duration", "x", "y", "z"});
    PolynomialSegment piece;
    const YAML::Node duration = reader.require(entry, "duration", name + ".duration");
    piece.duration = reader.number(duration, name + ".duration");
    if (!(piece.duration > 0.0)) {
      reader.fail(duration, name + ".duration", "duration must be positive", duration.Scalar());
    }
    const char* axes[3] = {"x", "y", "z"};
    std::vector<double> values[3];
    std::size_t columns = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const std::string field = name + "." + axes[axis];
      const YAML::Node coefficients = reader.require(entry, axes[axis], field);
      if (!coefficients.IsSequence()) {
        reader.fail(coefficients, field, "expected a list of coefficients",
                    reader.describe(coefficients));
      }
      if (coefficients.size() == 0) reader.fail(coefficients, field, "no coefficients");
      if (coefficients.size() > kMaxCoefficients) {
        reader.fail(coefficients, field,
                    "too many coefficients (at most " + std::to_string(kMaxCoefficients) + ")",
                    std::to_string(coefficients.size()));
      }
      for (std::size_t i = 0; i < coefficients.size(); ++i) {
        values[axis].push_back(
            reader.number(coefficients[i], field + "[" + std::to_string(i) + "]"));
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
    reader.fail(list, "segments", error.what());
  }
}

}  // namespace

Trajectory parseTrajectoryYaml(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw LoadError(source_name,
                    "line " + std::to_string(error.mark.line + 1) + ", column " +
                        std::to_string(error.mark.column + 1),
                    "YAML syntax error: " + error.msg);
  }
  try {
    return parse(root, source_name);
  } catch (const YAML::Exception& error) {
    // Structural surprises yaml-cpp reports itself (e.g. indexing a scalar).
    throw LoadError(source_name, "line " + std::to_string(error.mark.line + 1),
                    "unexpected structure: " + error.msg);
  }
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
