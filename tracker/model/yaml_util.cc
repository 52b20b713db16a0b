#include "tracker/model/yaml_util.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "tracker/model/error.h"

namespace qmocap {

int LineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

YAML::Node LoadYamlFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, "", "no such file");
  }
  try {
    YAML::Node node = YAML::LoadFile(path);
    if (!node.IsDefined() || node.IsNull()) {
      throw InputError(path, "", "file is empty");
    }
    return node;
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1), "",
                     "YAML syntax error: " + e.msg);
  } catch (const YAML::BadFile&) {
    throw InputError(path, "", "cannot be read");
  }
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    const std::string where =
        file_ + (LineOf(node_) ? ":" + std::to_string(LineOf(node_)) : "");
    throw InputError(where, path_.empty() ? "" : "key '" + path_ + "'",
                     "must be a mapping");
  }
}

std::string YamlMap::Qualified(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMap::Fail(const std::string& key, const std::string& message) const {
  const YAML::Node& const_node = node_;
  int line = node_.IsMap() ? LineOf(const_node[key]) : 0;
  if (line == 0) line = LineOf(node_);
  const std::string where = file_ + (line ? ":" + std::to_string(line) : "");
  throw InputError(where, "key '" + Qualified(key) + "'", message);
}

bool YamlMap::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node YamlMap::Get(const std::string& key) {
  used_.insert(key);
  // Absent and null keys both read as undefined, so getters use their default.
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& const_node = node_;  // const operator[] never inserts
  YAML::Node child = const_node[key];
  if (!child.IsDefined() || child.IsNull()) {
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return child;
}

namespace {

bool ToDouble(const YAML::Node& n, double* out) {
  if (!n.IsScalar()) return false;
  const std::string s = n.Scalar();
  if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == "nan" || s == "NaN") {
    *out = std::nan("");
    return true;
  }
  try {
    *out = n.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace

double YamlMap::Double(const std::string& key, double fallback) {
  YAML::Node n = Get(key);
  if (!n.IsDefined()) return fallback;
  double v = 0.0;
  if (!ToDouble(n, &v))
    Fail(key, "must be a number, got '" +
                  (n.IsScalar() ? n.Scalar() : std::string("a collection")) +
                  "'");
  if (!std::isfinite(v))
    Fail(key, "must be a finite number, got " + n.Scalar());
  return v;
}

double YamlMap::RequiredDouble(const std::string& key) {
  if (!Has(key)) Fail(key, "is required");
  return Double(key, 0.0);
}

int YamlMap::Int(const std::string& key, int fallback) {
  YAML::Node n = Get(key);
  if (!n.IsDefined()) return fallback;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    return n.as<int>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be an integer, got '" +
                  (n.IsScalar() ? n.Scalar() : std::string("a collection")) +
                  "'");
  }
}

int YamlMap::RequiredInt(const std::string& key) {
  if (!Has(key)) Fail(key, "is required");
  return Int(key, 0);
}

std::uint64_t YamlMap::Uint64(const std::string& key, std::uint64_t fallback) {
  YAML::Node n = Get(key);
  if (!n.IsDefined()) return fallback;
  try {
    if (!n.IsScalar() || (!n.Scalar().empty() && n.Scalar()[0] == '-')) {
      throw YAML::Exception(YAML::Mark(), "");
    }
    return n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be a non-negative integer, got '" +
                  (n.IsScalar() ? n.Scalar() : std::string("a collection")) +
                  "'");
  }
}

bool YamlMap::Bool(const std::string& key, bool fallback) {
  YAML::Node n = Get(key);
  if (!n.IsDefined()) return fallback;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "must be true or false");
  }
}

std::string YamlMap::String(const std::string& key,
                            const std::string& fallback) {
  YAML::Node n = Get(key);
  if (!n.IsDefined()) return fallback;
  if (!n.IsScalar()) Fail(key, "must be a string");
  return n.Scalar();
}

std::string YamlMap::RequiredString(const std::string& key) {
  if (!Has(key)) Fail(key, "is required");
  return String(key, "");
}

std::vector<double> YamlMap::Doubles(const std::string& key, int size) {
  auto v = OptionalDoubles(key, size);
  if (!v) Fail(key, "is required");
  return *v;
}

std::optional<std::vector<double>> YamlMap::OptionalDoubles(
    const std::string& key, int size) {
  YAML::Node n = Get(key);
  if (!n.IsDefined()) return std::nullopt;
  if (!n.IsSequence()) Fail(key, "must be a list of numbers");
  if (size >= 0 && static_cast<int>(n.size()) != size) {
    Fail(key, "must have " + std::to_string(size) + " numbers, got " +
                  std::to_string(n.size()));
  }
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    if (!ToDouble(n[i], &v) || !std::isfinite(v)) {
      Fail(key, "element " + std::to_string(i) + " must be a finite number");
    }
    out.push_back(v);
  }
  return out;
}

YamlMap YamlMap::Map(const std::string& key) {
  YAML::Node n = Get(key);
  if (n.IsDefined() && !n.IsMap()) Fail(key, "must be a mapping");
  return YamlMap(n, file_, Qualified(key));
}

YAML::Node YamlMap::Node(const std::string& key) { return Get(key); }

std::vector<std::string> YamlMap::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

void YamlMap::CheckNoUnknownKeys() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!used_.count(key)) {
      const int line = LineOf(kv.first);
      throw InputError(file_ + (line ? ":" + std::to_string(line) : ""),
                       "key '" + Qualified(key) + "'", "unknown key");
    }
  }
}

}  // namespace qmocap
