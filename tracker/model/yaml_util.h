// Strict YAML reading: every getter names the file, the key path and the line
// in its error, and CheckNoUnknownKeys() rejects keys nobody asked for, so a
// typo in a config never passes silently.
#ifndef QMOCAP_TRACKER_MODEL_YAML_UTIL_H_
#define QMOCAP_TRACKER_MODEL_YAML_UTIL_H_

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace qmocap {

// Parses a YAML file; throws InputError with the line on a syntax error or a
// missing file.
YAML::Node LoadYamlFile(const std::string& path);

// A view of one YAML mapping. `path` is the dotted key path of the node
// ("" at the root), used in messages: "scene.yaml:7: key 'camera.fx': ...".
class YamlMap {
 public:
  YamlMap(YAML::Node node, std::string file, std::string path = "");

  bool Has(const std::string& key) const;
  double Double(const std::string& key, double fallback);
  double RequiredDouble(const std::string& key);
  int Int(const std::string& key, int fallback);
  int RequiredInt(const std::string& key);
  std::uint64_t Uint64(const std::string& key, std::uint64_t fallback);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  std::string RequiredString(const std::string& key);
  // A list of exactly `size` numbers (size < 0: any length).
  std::vector<double> Doubles(const std::string& key, int size);
  std::optional<std::vector<double>> OptionalDoubles(const std::string& key,
                                                     int size);
  // A nested mapping; an absent key yields an empty mapping.
  YamlMap Map(const std::string& key);
  // The raw node (marks the key used); Null when absent.
  YAML::Node Node(const std::string& key);
  std::vector<std::string> Keys() const;

  // Throws InputError naming the first key that no getter asked for.
  void CheckNoUnknownKeys() const;

  // Throws InputError for `key` with this map's file, path and the key's line.
  [[noreturn]] void Fail(const std::string& key,
                         const std::string& message) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node Get(const std::string& key);
  std::string Qualified(const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> used_;
};

// The 1-based line of a node, or 0 when unknown.
int LineOf(const YAML::Node& node);

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_YAML_UTIL_H_
