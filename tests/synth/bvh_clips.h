// Hand-written BVH clips for the retargeting tests: joint rotations that
// encode known model angles (kinematics.h), in BVH channel text.
#ifndef QMOCAP_TESTS_SYNTH_BVH_CLIPS_H_
#define QMOCAP_TESTS_SYNTH_BVH_CLIPS_H_

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tracker/model/dof.h"

namespace qmocap::synth::testing {

inline constexpr double kDeg = M_PI / 180.0;

// Z Y X Euler angles (degrees) with R = Rz Ry Rx, the BVH channel order used.
inline Eigen::Vector3d ZyxDegrees(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d e = r.eulerAngles(2, 1, 0);
  return e / kDeg;
}

// The channel values "Z Y X" of a joint rotation.
inline std::string Channels(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d e = ZyxDegrees(r);
  std::ostringstream s;
  s.precision(10);
  s << e[0] << " " << e[1] << " " << e[2];
  return s.str();
}

// The arm's shoulder rotation of kinematics.h, as a BVH joint rotation whose
// rest pose has the arm hanging along -y.
inline Eigen::Matrix3d ShoulderRotation(Side side, double flex, double abd,
                                        double rot) {
  const double s = side == Side::kRight ? -1.0 : 1.0;
  return (Eigen::AngleAxisd(-flex, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(s * abd, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-s * rot, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

// The elbow's rotation for a flexion of `elbow` (arm hanging along -y).
inline Eigen::Matrix3d ElbowRotation(double elbow) {
  return Eigen::AngleAxisd(-elbow, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// Four poses (radians) spread over the arms' range.
inline std::vector<Pose> KnownPoses() {
  std::vector<Pose> poses;
  Pose p;
  p << 30, 20, 15, 60, 10, 45, -30, 90;
  poses.push_back(p * kDeg);
  p << 80, -20, 40, 100, 60, 10, 50, 30;
  poses.push_back(p * kDeg);
  p << -30, 70, -60, 45, 120, 30, 10, 120;
  poses.push_back(p * kDeg);
  p << 5, 5, 0, 20, 0, 85, 80, 140;
  poses.push_back(p * kDeg);
  return poses;
}

// Writes `text` into a folder of the running test (ctest runs the cases in
// parallel processes) under the temporary directory's `suite` folder.
inline std::string WriteTestFile(const std::string& suite,
                                 const std::string& name,
                                 const std::string& text) {
  std::string test =
      ::testing::UnitTest::GetInstance()->current_test_info()->name();
  for (char& c : test) {
    if (c == '/') c = '_';  // parameterised tests: "Case/3"
  }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / suite / test;
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

}  // namespace qmocap::synth::testing

#endif  // QMOCAP_TESTS_SYNTH_BVH_CLIPS_H_
