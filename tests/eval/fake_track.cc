// A stand-in for qmocap-track in the bench tests: copies the ground truth to
// estimate.csv, adding the offsets listed in SEQ_DIR/fake_perturb.txt, and
// writes a run.json. Fails with exit 4 when SEQ_DIR/fake_track_fail exists.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "tests/eval/eval_test_util.h"
#include "tracker/model/output.h"

int main(int argc, char** argv) {
  using namespace qmocap;
  namespace fs = std::filesystem;
  std::string seq, out;
  int particles = 100, threads = 1;
  unsigned long long seed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--particles" && i + 1 < argc) {
      particles = std::atoi(argv[++i]);
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--force" || a == "--quiet") {
    } else {
      seq = a;
    }
  }
  std::cerr << "fake track: tracking " << seq << " with " << particles
            << " particles\n";
  if (fs::exists(fs::path(seq) / "fake_track_fail")) {
    std::cerr << "fake track: simulated failure\n";
    return 4;
  }
  try {
    PoseTable t = ReadPoseCsv((fs::path(seq) / "groundtruth.csv").string());
    std::ifstream perturb(fs::path(seq) / "fake_perturb.txt");
    std::string dof;
    double deg;
    while (perturb >> dof >> deg)
      t = eval::testing::Perturbed(t, *DofIndex(dof), deg);
    StagedDir staged(out, true);
    WritePoseCsv((staged.path() / "estimate.csv").string(), t);
    WriteFileAtomic(
        staged.path() / "run.json",
        "{\"version\": \"fake\", \"seed\": " + std::to_string(seed) +
            ", \"threads\": " + std::to_string(threads) + ", \"particles\": " +
            std::to_string(particles) + ", \"config\": {}, \"frame_count\": " +
            std::to_string(t.frames.size()) +
            ", \"fps\": 25.0, \"ms_per_frame_median\": 40.0, "
            "\"per_frame\": [], \"skipped_frames\": [], \"timing\": {}}\n");
    staged.Commit();
  } catch (const std::exception& e) {
    std::cerr << "fake track: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
