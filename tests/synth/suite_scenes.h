// The scene files of the benchmark suite (scenes/suite/*.yaml but quick.yaml
// and the thresholds files) and of the generalisation variants
// (scenes/variants), sorted by name.
#ifndef QMOCAP_TESTS_SYNTH_SUITE_SCENES_H_
#define QMOCAP_TESTS_SYNTH_SUITE_SCENES_H_

#include <algorithm>
#include <filesystem>
#include <vector>

namespace qmocap::synth::testing {

inline const std::filesystem::path& SuiteDir() {
  static const std::filesystem::path dir =
      std::filesystem::path(QMOCAP_SOURCE_DIR) / "scenes" / "suite";
  return dir;
}

inline std::vector<std::filesystem::path> ScenesIn(
    const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> scenes;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml" && e.path().stem() != "quick" &&
        e.path().stem().string().rfind("thresholds", 0) != 0) {
      scenes.push_back(e.path());
    }
  }
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

inline std::vector<std::filesystem::path> SuiteScenes() {
  return ScenesIn(SuiteDir());
}

inline std::vector<std::filesystem::path> VariantScenes() {
  return ScenesIn(std::filesystem::path(QMOCAP_SOURCE_DIR) / "scenes" /
                  "variants");
}

}  // namespace qmocap::synth::testing

#endif  // QMOCAP_TESTS_SYNTH_SUITE_SCENES_H_
