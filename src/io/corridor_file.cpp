#include "cmpcc/io/corridor_file.hpp"

#include <cstdio>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/text_file.hpp"
#include "corridor_yaml.hpp"

namespace cmpcc::io {

namespace detail {

Corridor loadCmpccCorridor(const std::string& path, const YAML::Node& root,
                           const CleanupSettings& cleanup, CorridorLoadReport* report) {
  const YAML::Node version = requireChild(path, root, "", "version");
  if (!version.IsScalar() || version.Scalar() != "1") {
    throw LoadError(path, locate(version, "version"), "unsupported version (this reader knows 1)",
                    version.IsScalar() ? version.Scalar() : std::string("not a scalar"));
  }
  const YAML::Node list = requireChild(path, root, "", "polyhedra");
  requireSequence(path, list, "polyhedra");
  if (list.size() == 0) throw LoadError(path, locate(list, "polyhedra"), "no polyhedra");
  std::vector<Polyhedron> polyhedra;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "polyhedra[" + std::to_string(i) + "]";
    const YAML::Node entry = list[i];
    requireMap(path, entry, field);
    const YAML::Node faces = requireChild(path, entry, field, "faces");
    requireSequence(path, faces, field + ".faces");
    Polyhedron::Normals normals(static_cast<Eigen::Index>(faces.size()), 3);
    Eigen::VectorXd offsets(normals.rows());
    std::vector<std::string> face_fields;
    std::vector<YAML::Node> face_nodes;
    for (std::size_t j = 0; j < faces.size(); ++j) {
      const std::string face_field = field + ".faces[" + std::to_string(j) + "]";
      const YAML::Node face = faces[j];
      requireSequence(path, face, face_field);
      if (face.size() != 4) {
        throw LoadError(path, locate(face, face_field),
                        "expected 4 numbers [nx, ny, nz, d], got " + std::to_string(face.size()));
      }
      for (std::size_t k = 0; k < 4; ++k) {
        const double value = readNumber(path, face[k], face_field + "[" + std::to_string(k) + "]");
        if (k < 3) {
          normals(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k)) = value;
        } else {
          offsets(static_cast<Eigen::Index>(j)) = value;
        }
      }
      face_fields.push_back(face_field);
      face_nodes.push_back(face);
    }
    CleanupReport cleanup_report;
    polyhedra.push_back(buildPolyhedron(path, entry, field, face_fields, face_nodes, normals,
                                        offsets, cleanup, &cleanup_report));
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
  const YAML::Node root = detail::parseYamlDocument(text, path);
  try {
    if (root["polyhedrons"].IsDefined()) {
      return detail::loadAuthorsCorridor(path, root, cleanup, report);
    }
    const YAML::Node format = root["format"];
    if (format.IsDefined()) {
      if (format.IsScalar() && format.Scalar() == "cmpcc-corridor") {
        return detail::loadCmpccCorridor(path, root, cleanup, report);
      }
      throw LoadError(path, detail::locate(format, "format"),
                      "not a corridor format this reader knows (expected 'cmpcc-corridor')",
                      format.IsScalar() ? format.Scalar() : std::string("not a scalar"));
    }
  } catch (const YAML::Exception& error) {
    // Structural surprises yaml-cpp reports itself (e.g. a key that is a mapping).
    throw LoadError(path, "line " + std::to_string(error.mark.line + 1),
                    "unexpected structure: " + error.msg);
  }
  throw LoadError(path, "top level",
                  "unknown corridor format: expected the key 'polyhedrons' (authors' "
                  "corridor.yaml) or 'format: cmpcc-corridor'");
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

namespace {

std::string number(double value) {
  if (value == 0.0) value = 0.0;  // no "-0"
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

}  // namespace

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
      out << "      - [" << number(polyhedron.normals()(face, 0)) << ", "
          << number(polyhedron.normals()(face, 1)) << ", " << number(polyhedron.normals()(face, 2))
          << ", " << number(polyhedron.offset(face)) << "]\n";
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
