#include "cmpcc/io/corridor_file.hpp"

#include <fstream>
#include <ostream>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/text_file.hpp"
#include "cmpcc/io/yaml_reader.hpp"
#include "corridor_yaml.hpp"

namespace cmpcc::io {

namespace detail {

Corridor loadCmpccCorridor(const YamlField& root, const CleanupSettings& cleanup,
                           CorridorLoadReport* report) {
  const YamlField version = root.require("version");
  if (!version.isScalar() || version.node().Scalar() != "1") {
    version.fail("unsupported version (this reader knows 1)");
  }
  const YamlField list = root.require("polyhedra");
  list.requireSequence();
  if (list.size() == 0) list.fail("no polyhedra", "");
  std::vector<Polyhedron> polyhedra;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlField entry = list[i];
    entry.requireMap();
    const YamlField faces = entry.require("faces");
    faces.requireSequence();
    Polyhedron::Normals normals(static_cast<Eigen::Index>(faces.size()), 3);
    Eigen::VectorXd offsets(normals.rows());
    std::vector<YamlField> face_fields;
    for (std::size_t j = 0; j < faces.size(); ++j) {
      const YamlField face = faces[j];
      face.requireSequence();
      if (face.size() != 4) {
        face.fail("expected 4 numbers [nx, ny, nz, d], got " + std::to_string(face.size()));
      }
      for (std::size_t k = 0; k < 4; ++k) {
        const double value = face[k].number();
        if (k < 3) {
          normals(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k)) = value;
        } else {
          offsets(static_cast<Eigen::Index>(j)) = value;
        }
      }
      face_fields.push_back(face);
    }
    CleanupReport cleanup_report;
    polyhedra.push_back(
        buildPolyhedron(entry, face_fields, normals, offsets, cleanup, &cleanup_report));
    if (report != nullptr) report->polyhedra.push_back(cleanup_report);
  }
  if (report != nullptr) report->format = CorridorFormat::cmpcc_yaml;
  return Corridor(std::move(polyhedra));
}

}  // namespace detail

Corridor parseCorridor(const std::string& text, const std::string& path,
                       const CleanupSettings& cleanup, CorridorLoadReport* report) {
  try {
    cleanup.validate();
  } catch (const std::invalid_argument& error) {
    throw LoadError(path, "", error.what());
  }
  if (report != nullptr) *report = CorridorLoadReport{};
  const YamlReader reader(text, path);
  return YamlReader::guard(path, [&] {
    const YamlField root = reader.root();
    root.requireMap("a mapping of keys");
    if (root["polyhedrons"].node().IsDefined())
      return detail::loadAuthorsCorridor(root, cleanup, report);
    const YamlField format = root["format"];
    if (format.node().IsDefined()) {
      if (!format.isScalar() || format.node().Scalar() != "cmpcc-corridor") {
        format.fail("not a corridor format this reader knows (expected 'cmpcc-corridor')");
      }
      return detail::loadCmpccCorridor(root, cleanup, report);
    }
    root.fail(
        "unknown corridor format: expected the key 'polyhedrons' (authors' corridor.yaml) or "
        "'format: cmpcc-corridor'",
        "");
  });
}

Corridor loadCorridor(const std::string& path, const CleanupSettings& cleanup,
                      CorridorLoadReport* report) {
  try {
    cleanup.validate();
  } catch (const std::invalid_argument& error) {
    throw LoadError(path, "", error.what());
  }
  return parseCorridor(readTextFile(path), path, cleanup, report);
}

void writeCorridor(std::ostream& out, const Corridor& corridor, const std::string& description) {
  out << "# cmpcc corridor: polyhedron i is { x : n . x <= d } for every face [nx, ny, nz, d]\n"
         "# (unit outward normal n, offset d in metres). See docs/formats.md.\n";
  out << "format: cmpcc-corridor\nversion: 1\n";
  if (!description.empty()) {
    out << "description: \"";
    for (char c : description) {
      if (c == '"' || c == '\\') out << '\\';
      out << (c == '\n' ? ' ' : c);
    }
    out << "\"\n";
  }
  out << "polyhedra:\n";
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    const Polyhedron& polyhedron = corridor.polyhedron(i);
    out << "  - faces:  # " << i << "\n";
    for (Eigen::Index face = 0; face < polyhedron.faceCount(); ++face) {
      out << "      - [" << fullPrecisionNumberText(polyhedron.normals()(face, 0)) << ", "
          << fullPrecisionNumberText(polyhedron.normals()(face, 1)) << ", "
          << fullPrecisionNumberText(polyhedron.normals()(face, 2)) << ", "
          << fullPrecisionNumberText(polyhedron.offset(face)) << "]\n";
    }
  }
}

void saveCorridor(const std::string& path, const Corridor& corridor,
                  const std::string& description) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  writeCorridor(out, corridor, description);
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace cmpcc::io
