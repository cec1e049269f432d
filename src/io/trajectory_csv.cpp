#include "cmpcc/io/trajectory_csv.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/io/load_error.hpp"
#include "trajectory_text.hpp"

namespace cmpcc::io {

namespace {

const char* const kColumns[10] = {"t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"};

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trajectory_text::trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string lineName(std::size_t line) { return "line " + std::to_string(line); }

/// Column count from the header, or a LoadError naming the first wrong or missing column.
std::size_t readHeader(const std::vector<std::string_view>& fields, std::size_t line,
                       const std::string& file) {
  const std::size_t count = fields.size();
  for (std::size_t i = 0; i < std::min<std::size_t>(count, 10); ++i) {
    if (fields[i] != kColumns[i]) {
      throw LoadError(file, lineName(line) + ", column " + std::to_string(i + 1),
                      std::string("wrong header: expected '") + kColumns[i] +
                          "' (header is t,x,y,z[,vx,vy,vz[,ax,ay,az]])",
                      std::string(fields[i]));
    }
  }
  if (count > 10) {
    throw LoadError(file, lineName(line) + ", column 11",
                    "wrong header: unexpected column after az", std::string(fields[10]));
  }
  if (count != 4 && count != 7 && count != 10) {
    throw LoadError(file, lineName(line),
                    std::string("missing column '") + kColumns[count] +
                        "': the header is t,x,y,z optionally followed by vx,vy,vz and ax,ay,az",
                    std::string(fields.back()));
  }
  return count;
}

bool sameVector(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double scale = std::max({1.0, a.lpNorm<Eigen::Infinity>(), b.lpNorm<Eigen::Infinity>()});
  return (a - b).lpNorm<Eigen::Infinity>() <= 1e-6 * scale;
}

std::string vectorText(const Eigen::Vector3d& v) {
  return shortestNumberText(v.x()) + "," + shortestNumberText(v.y()) + "," +
         shortestNumberText(v.z());
}

const char* fitName(SampleFit fit) {
  switch (fit) {
    case SampleFit::cubic_spline:
      return "cubic spline (positions only)";
    case SampleFit::quintic_spline:
      return "quintic spline (positions and velocities)";
    case SampleFit::quintic_hermite:
      return "quintic Hermite (positions, velocities and accelerations)";
  }
  return "";
}

}  // namespace

Trajectory parseTrajectoryCsv(const std::string& text, const std::string& file,
                              const TrajectoryCsvOptions& options) {
  if (!(options.closure_tolerance >= 0.0) || !std::isfinite(options.closure_tolerance)) {
    throw std::invalid_argument("trajectory CSV options: closure_tolerance must be >= 0");
  }
  TrajectorySamples samples;
  std::vector<std::size_t> lines;  // file line of each sample, for messages
  std::size_t columns = 0;
  std::size_t line_number = 0;
  std::size_t position = 0;
  const std::string_view all(text);
  while (position <= all.size()) {
    const std::size_t newline = all.find('\n', position);
    std::string_view line = all.substr(position, newline - position);
    position = newline == std::string_view::npos ? all.size() + 1 : newline + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view content = trajectory_text::trim(line);
    if (content.empty() || content.front() == '#') continue;
    const std::vector<std::string_view> fields = splitFields(content);
    if (columns == 0) {
      columns = readHeader(fields, line_number, file);
      continue;
    }
    if (fields.size() != columns) {
      throw LoadError(file, lineName(line_number),
                      "ragged row: " + std::to_string(fields.size()) + " fields, the header has " +
                          std::to_string(columns),
                      std::string(content));
    }
    double values[10];
    for (std::size_t i = 0; i < columns; ++i) {
      const std::string location = lineName(line_number) + ", column " + kColumns[i];
      switch (parseNumber(fields[i], values[i])) {
        case NumberParse::ok:
          break;
        case NumberParse::not_finite:
          throw LoadError(file, location, "value is not finite", std::string(fields[i]));
        case NumberParse::not_a_number:
          throw LoadError(file, location, "not a number", std::string(fields[i]));
      }
    }
    if (!samples.times.empty() && !(values[0] > samples.times.back())) {
      throw LoadError(file, lineName(line_number) + ", column t",
                      "time does not increase (previous row, line " + std::to_string(lines.back()) +
                          ", has t = " + shortestNumberText(samples.times.back()) + ")",
                      std::string(fields[0]));
    }
    samples.times.push_back(values[0]);
    samples.positions.emplace_back(values[1], values[2], values[3]);
    if (columns >= 7) samples.velocities.emplace_back(values[4], values[5], values[6]);
    if (columns >= 10) samples.accelerations.emplace_back(values[7], values[8], values[9]);
    lines.push_back(line_number);
  }
  if (columns == 0) throw LoadError(file, "", "file is empty");

  // From the header: with no data rows the sample vectors cannot tell.
  const SampleFit fit = columns == 4   ? SampleFit::cubic_spline
                        : columns == 7 ? SampleFit::quintic_spline
                                       : SampleFit::quintic_hermite;
  const std::size_t needed = static_cast<std::size_t>(minimumSampleCount(fit));
  if (samples.times.size() < needed) {
    throw LoadError(file, "data rows",
                    "too few samples: the " + std::string(fitName(fit)) + " fit needs at least " +
                        std::to_string(needed),
                    std::to_string(samples.times.size()));
  }

  const std::size_t last = samples.times.size() - 1;
  const double gap = (samples.positions[last] - samples.positions[0]).lpNorm<Eigen::Infinity>();
  bool closed = false;
  switch (options.closure) {
    case CsvClosure::automatic:
      closed = gap <= options.closure_tolerance;
      break;
    case CsvClosure::open:
      break;
    case CsvClosure::closed:
      if (!(gap <= options.closure_tolerance)) {
        throw LoadError(file, lineName(lines[last]),
                        "closed lap requested, but the last position is " +
                            shortestNumberText(gap) +
                            " m from the first (it must repeat the first row)",
                        vectorText(samples.positions[last]));
      }
      closed = true;
      break;
  }
  if (closed) {
    if (!samples.velocities.empty() &&
        !sameVector(samples.velocities[last], samples.velocities[0])) {
      throw LoadError(file, lineName(lines[last]) + ", columns vx,vy,vz",
                      "closed lap (the last position repeats the first), but the velocity "
                      "differs from the first row's (" +
                          vectorText(samples.velocities[0]) + ")",
                      vectorText(samples.velocities[last]));
    }
    if (!samples.accelerations.empty() &&
        !sameVector(samples.accelerations[last], samples.accelerations[0])) {
      throw LoadError(file, lineName(lines[last]) + ", columns ax,ay,az",
                      "closed lap (the last position repeats the first), but the acceleration "
                      "differs from the first row's (" +
                          vectorText(samples.accelerations[0]) + ")",
                      vectorText(samples.accelerations[last]));
    }
    // The seam is one point: the fit takes the first row's values at both ends.
    samples.positions[last] = samples.positions[0];
    if (!samples.velocities.empty()) samples.velocities[last] = samples.velocities[0];
    if (!samples.accelerations.empty()) samples.accelerations[last] = samples.accelerations[0];
  }
  try {
    return fitSamples(samples, closed ? TrajectoryTopology::closed : TrajectoryTopology::open);
  } catch (const std::invalid_argument& error) {
    throw LoadError(file, "data rows", std::string("cannot fit the samples: ") + error.what());
  }
}

Trajectory loadTrajectoryCsv(const std::string& path, const TrajectoryCsvOptions& options) {
  return parseTrajectoryCsv(trajectory_text::readFile(path), path, options);
}

void saveTrajectoryCsv(std::ostream& out, const TrajectorySamples& samples) {
  const bool with_v = !samples.velocities.empty();
  const bool with_a = with_v && !samples.accelerations.empty();
  out << "t,x,y,z" << (with_v ? ",vx,vy,vz" : "") << (with_a ? ",ax,ay,az" : "") << "\n";
  for (std::size_t i = 0; i < samples.times.size(); ++i) {
    out << shortestNumberText(samples.times[i]) << "," << vectorText(samples.positions[i]);
    if (with_v) out << "," << vectorText(samples.velocities[i]);
    if (with_a) out << "," << vectorText(samples.accelerations[i]);
    out << "\n";
  }
}

}  // namespace cmpcc::io
