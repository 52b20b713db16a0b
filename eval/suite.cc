#include "eval/suite.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tracker/model/error.h"
#include "tracker/model/yaml_util.h"

namespace qmocap::eval {
namespace fs = std::filesystem;

namespace {

bool IsReservedName(const std::string& file_name) {
  return file_name == "quick.yaml" || file_name.rfind("thresholds", 0) == 0;
}

QuickConfig LoadQuick(const fs::path& path, const Suite& suite) {
  const std::string file = path.string();
  YamlMap map(LoadYamlFile(file), file);
  QuickConfig q;
  const YAML::Node scenes = map.Node("scenes");
  if (!scenes.IsSequence() || scenes.size() == 0) {
    map.Fail("scenes", "must be a non-empty list of scene names");
  }
  for (const YAML::Node& s : scenes) {
    const std::string name = s.as<std::string>();
    const bool known =
        std::any_of(suite.scenes.begin(), suite.scenes.end(),
                    [&](const SceneEntry& e) { return e.name == name; });
    if (!known) {
      map.Fail("scenes",
               "'" + name + "' is not a scene of " + suite.dir.string());
    }
    q.scenes.push_back(name);
  }
  if (map.Has("frames")) {
    q.frames = map.RequiredInt("frames");
    if (*q.frames <= 0) map.Fail("frames", "must be > 0");
  }
  if (map.Has("size")) {
    const std::vector<double> size = map.Doubles("size", 2);
    q.width = static_cast<int>(size[0]);
    q.height = static_cast<int>(size[1]);
    if (*q.width <= 0 || *q.height <= 0 || *q.width != size[0] ||
        *q.height != size[1]) {
      map.Fail("size", "must be two positive integers [W, H]");
    }
  }
  if (map.Has("particles")) {
    q.particles = map.RequiredInt("particles");
    if (*q.particles <= 0) map.Fail("particles", "must be > 0");
  }
  if (map.Has("thresholds")) {
    q.thresholds = suite.dir / map.RequiredString("thresholds");
    if (!fs::exists(q.thresholds)) {
      map.Fail("thresholds", q.thresholds.string() + " does not exist");
    }
  }
  map.CheckNoUnknownKeys();
  return q;
}

}  // namespace

Suite LoadSuite(const fs::path& dir) {
  if (!fs::is_directory(dir)) {
    throw InputError(dir.string(), "", "is not a suite folder");
  }
  Suite suite;
  suite.dir = dir;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || e.path().extension() != ".yaml") continue;
    if (IsReservedName(name)) continue;
    suite.scenes.push_back({e.path().stem().string(), e.path()});
  }
  std::sort(
      suite.scenes.begin(), suite.scenes.end(),
      [](const SceneEntry& a, const SceneEntry& b) { return a.name < b.name; });
  if (suite.scenes.empty()) {
    throw InputError(dir.string(), "", "holds no scene files (*.yaml)");
  }
  if (fs::exists(dir / "thresholds.yaml"))
    suite.thresholds = dir / "thresholds.yaml";
  if (fs::exists(dir / "quick.yaml"))
    suite.quick = LoadQuick(dir / "quick.yaml", suite);
  return suite;
}

std::string Shard::ToString() const {
  return std::to_string(index) + "/" + std::to_string(count);
}

Shard ParseShard(const std::string& text) {
  Shard s;
  int consumed = 0;
  if (std::sscanf(text.c_str(), "%d/%d%n", &s.index, &s.count, &consumed) !=
          2 ||
      consumed != static_cast<int>(text.size()) || s.count < 1 || s.index < 0 ||
      s.index >= s.count) {
    throw InputError(
        "", "--shard",
        "must be K/N with 0 <= K < N (e.g. 0/4), got '" + text + "'");
  }
  return s;
}

std::vector<SceneEntry> SelectScenes(const Suite& suite, bool quick,
                                     const std::vector<std::string>& names,
                                     const Shard& shard) {
  std::vector<SceneEntry> pool;
  if (quick) {
    if (!suite.quick) {
      throw InputError((suite.dir / "quick.yaml").string(), "",
                       "--quick needs this file (scenes: [names], frames: N, "
                       "size: [W, H])");
    }
    for (const SceneEntry& e : suite.scenes) {
      if (std::find(suite.quick->scenes.begin(), suite.quick->scenes.end(),
                    e.name) != suite.quick->scenes.end()) {
        pool.push_back(e);
      }
    }
  } else {
    pool = suite.scenes;
  }
  if (!names.empty()) {
    for (const std::string& n : names) {
      const bool in_suite =
          std::any_of(suite.scenes.begin(), suite.scenes.end(),
                      [&](const SceneEntry& e) { return e.name == n; });
      if (!in_suite) {
        std::string known;
        for (const SceneEntry& e : suite.scenes) known += " " + e.name;
        throw InputError("", "--scene",
                         "'" + n + "' is not a scene of " + suite.dir.string() +
                             " (scenes:" + known + ")");
      }
    }
    std::vector<SceneEntry> chosen;
    // --scene picks from the whole suite, even with --quick.
    for (const SceneEntry& e : suite.scenes) {
      if (std::find(names.begin(), names.end(), e.name) != names.end()) {
        chosen.push_back(e);
      }
    }
    pool = chosen;
  }
  std::vector<SceneEntry> out;
  for (std::size_t i = shard.index; i < pool.size(); i += shard.count) {
    out.push_back(pool[i]);
  }
  return out;
}

std::string HashHex(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx",
                static_cast<unsigned long long>(h));
  return buf;
}

std::string SequenceCacheKey(const std::string& scene_bytes,
                             const std::string& generator_version,
                             std::optional<int> frames,
                             std::optional<int> width,
                             std::optional<int> height) {
  std::string material = scene_bytes;
  material += '\0';
  material += generator_version;
  material += '\0';
  material += "frames=" + (frames ? std::to_string(*frames) : std::string("-"));
  material +=
      ";size=" + (width ? std::to_string(*width) + "x" + std::to_string(*height)
                        : std::string("-"));
  return HashHex(material);
}

std::string ReadFileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace qmocap::eval
