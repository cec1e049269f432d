#include "corridor_yaml.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/text_file.hpp"

namespace cmpcc::io::detail {

namespace {

const char* typeName(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::string shortValue(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter emitter;
  emitter.SetSeqFormat(YAML::Flow);
  emitter.SetMapFormat(YAML::Flow);
  emitter << node;
  std::string value = emitter.c_str();
  for (char& c : value) {
    if (c == '\n') c = ' ';
  }
  return value.size() > 60 ? value.substr(0, 57) + "..." : value;
}

}  // namespace

std::string locate(const YAML::Node& node, const std::string& field) {
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  if (mark.is_null() || mark.line < 0) return field;
  return "line " + std::to_string(mark.line + 1) + ", " + field;
}

YAML::Node readYamlDocument(const std::string& path) {
  return parseYamlDocument(readTextFile(path), path);
}

YAML::Node parseYamlDocument(const std::string& text, const std::string& path) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw LoadError(path, "", "the file is empty");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw LoadError(path,
                    "line " + std::to_string(error.mark.line + 1) + ", column " +
                        std::to_string(error.mark.column + 1),
                    "not valid YAML: " + error.msg);
  }
  if (!root.IsMap()) {
    throw LoadError(path, "top level",
                    std::string("expected a mapping of keys, got ") + typeName(root),
                    shortValue(root));
  }
  return root;
}

YAML::Node requireChild(const std::string& path, const YAML::Node& parent, const std::string& field,
                        const std::string& key) {
  const std::string child_field = field.empty() ? key : field + "." + key;
  const YAML::Node child = parent[key];
  if (!child.IsDefined()) {
    throw LoadError(path, locate(parent, child_field), "missing field '" + key + "'");
  }
  return child;
}

void requireSequence(const std::string& path, const YAML::Node& node, const std::string& field) {
  if (!node.IsSequence()) {
    throw LoadError(path, locate(node, field),
                    std::string("expected a sequence, got ") + typeName(node), shortValue(node));
  }
}

void requireMap(const std::string& path, const YAML::Node& node, const std::string& field) {
  if (!node.IsMap()) {
    throw LoadError(path, locate(node, field),
                    std::string("expected a mapping, got ") + typeName(node), shortValue(node));
  }
}

double readNumber(const std::string& path, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) {
    throw LoadError(path, locate(node, field),
                    std::string("expected a number, got ") + typeName(node), shortValue(node));
  }
  const std::string& text = node.Scalar();
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == ".nan" || lower == ".inf" || lower == "+.inf" || lower == "-.inf") {
    throw LoadError(path, locate(node, field), "not a finite number", text);
  }
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw LoadError(path, locate(node, field), "not a number", text);
  }
  if (!std::isfinite(value)) {
    throw LoadError(path, locate(node, field), "not a finite number", text);
  }
  return value;
}

Polyhedron buildPolyhedron(const std::string& path, const YAML::Node& node,
                           const std::string& polyhedron_field,
                           const std::vector<std::string>& normal_fields,
                           const std::vector<YAML::Node>& normal_nodes,
                           const Polyhedron::Normals& normals, const Eigen::VectorXd& offsets,
                           const CleanupSettings& cleanup, CleanupReport* report) {
  for (Eigen::Index face = 0; face < normals.rows(); ++face) {
    const double length = normals.row(face).norm();
    if (length < 1e-12) {
      std::ostringstream value;
      value << normals(face, 0) << ", " << normals(face, 1) << ", " << normals(face, 2);
      throw LoadError(path,
                      locate(normal_nodes[static_cast<std::size_t>(face)],
                             normal_fields[static_cast<std::size_t>(face)]),
                      "zero normal", value.str());
    }
    // |d| / |n| overflowing would make the normalised offset infinite.
    if (!std::isfinite(offsets(face) / length)) {
      throw LoadError(path,
                      locate(normal_nodes[static_cast<std::size_t>(face)],
                             normal_fields[static_cast<std::size_t>(face)]),
                      "normal too short for its offset");
    }
  }
  try {
    return cleanPolyhedron(Polyhedron(normals, offsets), cleanup, report);
  } catch (const std::invalid_argument& error) {
    throw LoadError(path, locate(node, polyhedron_field),
                    std::string("invalid polyhedron (") + std::to_string(normals.rows()) +
                        " faces): " + error.what());
  }
}

}  // namespace cmpcc::io::detail
