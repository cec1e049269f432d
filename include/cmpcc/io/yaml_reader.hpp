#pragma once
/// @file
/// The one YAML reader of every loader (trajectory, corridor and world files, scenario files):
/// typed access to the fields of a document, and errors that name the file, the line, the
/// dotted field path and the value ("scene.yaml: line 7, planner.dt: not a number (value:
/// 'fast')"), all as io::LoadError.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cmpcc/io/load_error.hpp"

namespace cmpcc::io {

class YamlReader;

/// One node of a document, with its field path ("polyhedra[2].faces[0]", "" at the top level)
/// and the line where it is, or where it is missing: a missing field is reported at the line of
/// the mapping that lacks it. Cheap to copy; it refers to the YamlReader's file name.
class YamlField {
 public:
  const std::string& file() const { return *file_; }
  /// The dotted path, "" for the document itself.
  const std::string& path() const { return path_; }
  /// "line 7, planner.dt" ("top level" for the document; no line when none is known).
  std::string location() const;
  /// The 1-based line, 0 when unknown.
  int line() const;
  const YAML::Node& node() const { return node_; }

  /// Defined and not null (`key:` with nothing after it counts as absent).
  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  bool isScalar() const { return node_.IsScalar(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isMap() const { return node_.IsMap(); }
  /// The number of entries of a sequence or mapping (0 otherwise).
  std::size_t size() const { return node_.size(); }
  /// The value as a message shows it: a scalar's text, a collection in flow style on one line
  /// (cut at 60 characters), "" when absent.
  std::string text() const;
  /// "a scalar", "a sequence", "a mapping", "null" or "nothing".
  const char* typeName() const;

  /// The entry `key` of a mapping (absent, with path `path.key`, when there is none).
  YamlField operator[](const std::string& key) const;
  /// The entry `index` of a sequence (path `path[index]`).
  YamlField operator[](std::size_t index) const;
  /// The entry `key`, or "missing field 'key'" at this mapping's line.
  YamlField require(const std::string& key) const;

  /// Fails with "expected <what>, got <type>" unless a mapping / a sequence.
  const YamlField& requireMap(const std::string& what = "a mapping") const;
  const YamlField& requireSequence(const std::string& what = "a sequence") const;
  /// Every key of this mapping is one of `allowed`; else "unknown field" at the key's line, the
  /// key as the value (a misspelt field is an error, not silently ignored).
  void checkKeys(std::initializer_list<std::string_view> allowed) const;
  void checkKeys(const std::vector<std::string>& allowed) const;

  /// A finite number (core parseNumber: the whole text, no inf or nan): "expected a number, got
  /// <type>", "not a number" or "not a finite number" otherwise.
  double number() const;
  /// number() of the entry `key`, or `fallback` when it is absent.
  double number(const std::string& key, double fallback) const;
  /// A decimal integer in [lowest, highest]: "not an integer" or "must be in [lo, hi]" otherwise.
  std::int64_t integer(std::int64_t lowest, std::int64_t highest) const;
  /// true or false (YAML 1.2's spellings only): "expected true or false" otherwise.
  bool boolean() const;
  /// A scalar's text: "missing" when absent, "expected a string, got <type>" otherwise.
  std::string string() const;
  /// A sequence of exactly `count` finite numbers; `shape` names them in the message
  /// ("expected 3 numbers [x, y, z], got 2").
  Eigen::VectorXd numbers(int count, const char* shape) const;
  /// numbers(3, "[x, y, z]").
  Eigen::Vector3d vector3() const;

  /// Throws LoadError(file, location(), message, value).
  [[noreturn]] void fail(const std::string& message, const std::string& value) const;
  /// fail() with text() as the value.
  [[noreturn]] void fail(const std::string& message) const;

  // Only a YamlReader makes fields (root()), and a field its entries.
  friend YamlReader;

 private:
  YamlField(std::shared_ptr<const std::string> file, YAML::Node node, std::string path, int line)
      : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)), line_(line) {}

  std::shared_ptr<const std::string> file_;
  YAML::Node node_;
  std::string path_;
  int line_ = 0;  ///< the line to report when the node has none (a missing field's parent's)
};

/// A parsed YAML document of one file.
class YamlReader {
 public:
  /// Parses `text` of `file`: LoadError "the file is empty" (only white space and comments) or,
  /// at the line and column, "not valid YAML: <yaml-cpp's reason>".
  YamlReader(const std::string& text, const std::string& file);

  const std::string& file() const { return *file_; }
  /// The document (its path "", its location "top level").
  YamlField root() const;

  /// Runs `read`, turning the errors yaml-cpp raises while a tree is walked (a key that is
  /// itself a mapping, nesting too deep) into LoadError "unexpected structure" at their line.
  template <class Read>
  static auto guard(const std::string& file, Read&& read) -> decltype(read()) {
    try {
      return read();
    } catch (const YAML::Exception& error) {
      throw LoadError(file, "line " + std::to_string(error.mark.line + 1),
                      "unexpected structure: " + error.msg);
    }
  }

 private:
  std::shared_ptr<const std::string> file_;
  YAML::Node root_;
};

}  // namespace cmpcc::io
