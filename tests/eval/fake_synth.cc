// A stand-in for qmocap-synth in the bench tests: same command line, writes a
// tiny sequence folder (sequence.yaml, groundtruth.csv) in a few milliseconds.
// The scene YAML may hold: frames: N, fixed: [dofs], perturb_deg: {dof: deg}
// (passed on to fake_track), synth_fail: true, track_fail: true.
// Every call is appended to $FAKE_SYNTH_CALLS when set.
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "tests/eval/eval_test_util.h"
#include "tracker/model/output.h"

int main(int argc, char** argv) {
  using namespace qmocap;
  std::string scene, out;
  int frames = -1, width = 320, height = 240;
  bool force = false;
  std::string args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    args += " " + a;
    if (a == "--version") {
      const char* v = std::getenv("FAKE_SYNTH_VERSION");
      std::cout << (v ? v : "fake-synth 1") << "\n";
      return 0;
    } else if (a == "-o" && i + 1 < argc) {
      out = argv[++i];
      args += std::string(" ") + argv[i];
    } else if (a == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
      args += std::string(" ") + argv[i];
    } else if (a == "--size" && i + 1 < argc) {
      std::sscanf(argv[++i], "%dx%d", &width, &height);
      args += std::string(" ") + argv[i];
    } else if (a == "--force") {
      force = true;
    } else if (a == "--quiet" || a == "--seed") {
      if (a == "--seed") ++i;
    } else {
      scene = a;
    }
  }
  if (const char* calls = std::getenv("FAKE_SYNTH_CALLS")) {
    std::ofstream(calls, std::ios::app) << args << "\n";
  }
  try {
    const YAML::Node s = YAML::LoadFile(scene);
    std::cerr << "fake synth: rendering " << scene << "\n";
    if (s["synth_fail"] && s["synth_fail"].as<bool>()) {
      std::cerr << "fake synth: simulated failure\n";
      return 3;
    }
    if (frames < 0) frames = s["frames"] ? s["frames"].as<int>() : 20;
    StagedDir staged(out, force);
    std::vector<int> fixed;
    if (s["fixed"]) {
      for (const auto& d : s["fixed"])
        fixed.push_back(*DofIndex(d.as<std::string>()));
    }
    SequenceInfo info = eval::testing::WriteSequence(
        staged.path(), eval::testing::SmoothMotion(frames), scene, fixed);
    info.camera = Camera::Default(width, height);
    info.generator_version = "fake-synth 1";
    WriteSequenceInfo(staged.path() / "sequence.yaml", info);
    std::ofstream perturb(staged.path() / "fake_perturb.txt");
    if (s["perturb_deg"]) {
      for (const auto& kv : s["perturb_deg"]) {
        perturb << kv.first.as<std::string>() << " " << kv.second.as<double>()
                << "\n";
      }
    }
    if (s["track_fail"] && s["track_fail"].as<bool>()) {
      std::ofstream(staged.path() / "fake_track_fail") << "1\n";
    }
    perturb.close();
    staged.Commit();
  } catch (const std::exception& e) {
    std::cerr << "fake synth: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
