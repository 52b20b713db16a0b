// A benchmark suite folder (docs/bench.md):
//   SUITE_DIR/<scene>.yaml        one scene per file; the scene name is the
//   stem SUITE_DIR/quick.yaml          the quick CI subset: scenes: [names],
//                                 frames: N, size: [W, H], and optionally
//                                 particles: N, thresholds: FILE
//   SUITE_DIR/thresholds.yaml     the suite's accuracy gate (thresholds.h)
// Files named quick.yaml or thresholds*.yaml are not scenes.
#ifndef QMOCAP_EVAL_SUITE_H_
#define QMOCAP_EVAL_SUITE_H_

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace qmocap::eval {

struct SceneEntry {
  std::string name;
  std::filesystem::path file;
};

struct QuickConfig {
  std::vector<std::string> scenes;
  std::optional<int> frames;
  std::optional<int> width, height;
  std::optional<int> particles;
  std::filesystem::path thresholds;  // empty: the suite's thresholds.yaml
};

struct Suite {
  std::filesystem::path dir;
  std::vector<SceneEntry> scenes;    // sorted by name
  std::optional<QuickConfig> quick;  // from quick.yaml when present
  std::filesystem::path thresholds;  // thresholds.yaml, empty when absent
};

// Throws InputError for a missing folder, a folder without scenes, or a bad
// quick.yaml (unknown keys, scenes that are not in the suite).
Suite LoadSuite(const std::filesystem::path& dir);

// --shard K/N: every N-th scene starting at K (0 <= K < N).
struct Shard {
  int index = 0;
  int count = 1;
  std::string ToString() const;
};
// Parses "K/N"; throws InputError naming --shard.
Shard ParseShard(const std::string& text);

// The scenes to run: the quick subset when `quick`, then only `names` when
// not empty (each must exist), then the shard's share. Order is the suite's.
std::vector<SceneEntry> SelectScenes(const Suite& suite, bool quick,
                                     const std::vector<std::string>& names,
                                     const Shard& shard);

// 64-bit FNV-1a, as 16 hex digits: a cache key, not a cryptographic hash.
std::string HashHex(std::string_view bytes);

// The cache key of a synthesised sequence: the scene file's bytes, the
// generator version and the frames/size overrides.
std::string SequenceCacheKey(const std::string& scene_bytes,
                             const std::string& generator_version,
                             std::optional<int> frames,
                             std::optional<int> width,
                             std::optional<int> height);

std::string ReadFileBytes(const std::filesystem::path& path);

}  // namespace qmocap::eval

#endif  // QMOCAP_EVAL_SUITE_H_
