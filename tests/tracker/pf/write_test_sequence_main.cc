// Writes a test sequence folder: write_test_sequence DIR [frames] [clutter 0/1]
// [width]. For trying the tracker by hand without the synth module.
#include <cstdlib>
#include <string>

#include "tests/tracker/pf/test_scene.h"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const int frames = argc > 2 ? std::atoi(argv[2]) : 30;
  const bool clutter = argc > 3 && std::string(argv[3]) == "1";
  const int width = argc > 4 ? std::atoi(argv[4]) : 640;
  const qmocap::Camera camera = qmocap::Camera::Default(width, width * 3 / 4);
  qmocap::pf::testing::WriteTestSequence(argv[1], qmocap::Model{}, camera,
                                         frames, clutter);
  return 0;
}
