#include "cmpcc/io/yaml_reader.hpp"

#include <algorithm>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::io {

std::string YamlField::location() const {
  const std::string where = path_.empty() ? "top level" : path_;
  const int at = line();
  return at > 0 ? "line " + std::to_string(at) + ", " + where : where;
}

int YamlField::line() const {
  if (node_.IsDefined() && !node_.IsNull()) {
    const YAML::Mark mark = node_.Mark();
    if (!mark.is_null() && mark.line >= 0) return mark.line + 1;
  }
  return line_;
}

std::string YamlField::text() const {
  if (!present()) return "";
  if (node_.IsScalar()) return node_.Scalar();
  YAML::Emitter emitter;
  emitter.SetSeqFormat(YAML::Flow);
  emitter.SetMapFormat(YAML::Flow);
  emitter << node_;
  std::string value = emitter.c_str();
  std::replace(value.begin(), value.end(), '\n', ' ');
  return value.size() > 60 ? value.substr(0, 57) + "..." : value;
}

const char* YamlField::typeName() const {
  if (!node_.IsDefined()) return "nothing";
  switch (node_.Type()) {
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

// Absent entries are valid, undefined nodes (yaml-cpp's const lookups return "zombie" nodes
// whose Type() and Mark() throw), so that every query on them is safe.
YamlField YamlField::operator[](const std::string& key) const {
  YAML::Node child(YAML::NodeType::Undefined);
  int at = line();
  if (node_.IsMap()) {
    const YAML::Node found = node_[key];
    if (found.IsDefined()) child.reset(found);
    // yaml-cpp marks an empty value (`key:`) where the next token starts, often a line below:
    // such a field is reported at its key's line.
    if (found.IsDefined() && found.IsNull()) {
      for (const auto& entry : node_) {
        if (entry.first.IsScalar() && entry.first.Scalar() == key) at = entry.first.Mark().line + 1;
      }
    }
  }
  return YamlField(file_, child, path_.empty() ? key : path_ + "." + key, at);
}

YamlField YamlField::operator[](std::size_t index) const {
  YAML::Node child(YAML::NodeType::Undefined);
  if (node_.IsSequence() && index < node_.size()) child.reset(node_[index]);
  return YamlField(file_, child, path_ + "[" + std::to_string(index) + "]", line());
}

YamlField YamlField::require(const std::string& key) const {
  YamlField child = (*this)[key];
  if (!child.present()) child.fail("missing field '" + key + "'", "");
  return child;
}

const YamlField& YamlField::requireMap(const std::string& what) const {
  if (!node_.IsMap()) fail("expected " + what + ", got " + typeName());
  return *this;
}

const YamlField& YamlField::requireSequence(const std::string& what) const {
  if (!node_.IsSequence()) fail("expected " + what + ", got " + typeName());
  return *this;
}

void YamlField::checkKeys(std::initializer_list<std::string_view> allowed) const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      YamlField(file_, entry.first, path_.empty() ? key : path_ + "." + key, line())
          .fail("unknown field", key);
    }
  }
}

void YamlField::checkKeys(const std::vector<std::string>& allowed) const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      YamlField(file_, entry.first, path_.empty() ? key : path_ + "." + key, line())
          .fail("unknown field", key);
    }
  }
}

double YamlField::number() const {
  if (!node_.IsScalar()) fail(std::string("expected a number, got ") + typeName());
  double value = 0.0;
  switch (parseNumber(node_.Scalar(), value)) {
    case NumberParse::ok:
      return value;
    case NumberParse::not_finite:
      fail("not a finite number");
    case NumberParse::not_a_number:
      break;
  }
  fail("not a number");
}

double YamlField::number(const std::string& key, double fallback) const {
  const YamlField child = (*this)[key];
  return child.present() ? child.number() : fallback;
}

std::int64_t YamlField::integer(std::int64_t lowest, std::int64_t highest) const {
  if (!node_.IsScalar()) fail(std::string("expected an integer, got ") + typeName());
  std::int64_t value = 0;
  if (!parseInteger(node_.Scalar(), value)) fail("not an integer");
  if (value < lowest || value > highest) {
    fail("must be in [" + std::to_string(lowest) + ", " + std::to_string(highest) + "]");
  }
  return value;
}

bool YamlField::boolean() const {
  if (node_.IsScalar()) {
    if (node_.Scalar() == "true") return true;
    if (node_.Scalar() == "false") return false;
  }
  fail("expected true or false");
}

std::string YamlField::string() const {
  if (!present()) fail("missing", "");
  if (!node_.IsScalar()) fail(std::string("expected a string, got ") + typeName());
  return node_.Scalar();
}

Eigen::VectorXd YamlField::numbers(int count, const char* shape) const {
  requireSequence(std::to_string(count) + " numbers " + shape);
  if (static_cast<int>(node_.size()) != count) {
    fail("expected " + std::to_string(count) + " numbers " + shape + ", got " +
         std::to_string(node_.size()));
  }
  Eigen::VectorXd values(count);
  for (int i = 0; i < count; ++i) values(i) = (*this)[static_cast<std::size_t>(i)].number();
  return values;
}

Eigen::Vector3d YamlField::vector3() const { return numbers(3, "[x, y, z]"); }

void YamlField::fail(const std::string& message, const std::string& value) const {
  throw LoadError(*file_, location(), message, value);
}

void YamlField::fail(const std::string& message) const { fail(message, text()); }

YamlReader::YamlReader(const std::string& text, const std::string& file)
    : file_(std::make_shared<const std::string>(file)) {
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw LoadError(file,
                    "line " + std::to_string(error.mark.line + 1) + ", column " +
                        std::to_string(error.mark.column + 1),
                    "not valid YAML: " + error.msg);
  }
  if (!root_.IsDefined() || root_.IsNull()) throw LoadError(file, "", "the file is empty");
}

YamlField YamlReader::root() const { return YamlField(file_, root_, "", 0); }

}  // namespace cmpcc::io
