#include "tests/eval/eval_test_util.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "tracker/model/output.h"

namespace qmocap::eval::testing {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const ::testing::TestInfo* info =
      ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::temp_directory_path() / "qmocap_eval_tests" /
      (std::string(info->test_suite_name()) + "." + info->name()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

PoseTable SmoothMotion(int frames) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  // Centre and amplitude (deg) per DOF, inside the default limits.
  const double centre[kNumDofs] = {30, 20, 0, 60, 25, 30, 10, 50};
  const double amplitude[kNumDofs] = {25, 15, 30, 40, 20, 20, 25, 35};
  PoseTable t;
  for (int f = 0; f < frames; ++f) {
    Pose p;
    for (int d = 0; d < kNumDofs; ++d) {
      p[d] = (centre[d] +
              amplitude[d] * std::sin(0.07 * f * (1 + 0.15 * d) + 0.5 * d)) *
             kDeg;
    }
    t.frames.push_back(f);
    t.poses.push_back(p);
  }
  return t;
}

SequenceInfo WriteSequence(const fs::path& seq_dir, const PoseTable& motion,
                           const std::string& scene_file,
                           const std::vector<int>& fixed) {
  fs::create_directories(seq_dir);
  SequenceInfo info;
  info.frame_count = static_cast<int>(motion.frames.size());
  info.fps = 15.0;
  info.camera = Camera::Default(320, 240);
  for (int d : fixed) info.model.fixed[d] = true;
  info.scene_file = scene_file;
  info.seed = 7;
  info.backend = "test";
  info.generator_version = "test-1";
  WriteSequenceInfo(seq_dir / "sequence.yaml", info);
  WritePoseCsv((seq_dir / "groundtruth.csv").string(), motion);
  return info;
}

void WriteEstimate(const fs::path& out_dir, const PoseTable& estimate,
                   double fps) {
  fs::create_directories(out_dir);
  WritePoseCsv((out_dir / "estimate.csv").string(), estimate);
  if (fps > 0.0) {
    std::ostringstream run;
    run << "{\"version\": \"test\", \"seed\": 3, \"threads\": 1, "
           "\"particles\": 100, \"config\": {}, \"frame_count\": "
        << estimate.frames.size() << ", \"fps\": " << fps
        << ", \"ms_per_frame_median\": " << 1000.0 / fps
        << ", \"per_frame\": [], \"skipped_frames\": [], \"timing\": {}}\n";
    WriteText(out_dir / "run.json", run.str());
  }
}

PoseTable Perturbed(const PoseTable& table, int dof, double offset_deg) {
  PoseTable out = table;
  for (Pose& p : out.poses) p[dof] += offset_deg * std::numbers::pi / 180.0;
  return out;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

int RunCommand(const std::string& command, std::string* output) {
  output->clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0)
    output->append(buf, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace qmocap::eval::testing
