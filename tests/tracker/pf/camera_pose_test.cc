// The camera pose from the first frame's joint positions (camera_pose.h).
#include "tracker/pf/camera_pose.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>
#include <vector>

#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"

namespace qmocap::pf {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Pose ArmsPose() {
  Pose x;
  x << 30 * kDeg, 40 * kDeg, 10 * kDeg, 70 * kDeg, 10 * kDeg, 25 * kDeg,
      -20 * kDeg, 40 * kDeg;
  return x;
}

// Shoulders, elbows and wrists of both arms as `camera` sees them.
std::vector<JointPixel> Project(const Model& model, const Pose& pose,
                                const Camera& camera, double noise_px,
                                std::mt19937* rng) {
  const Kinematics kin = ForwardKinematics(model, pose);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<JointPixel> out;
  for (Side s : kSides) {
    for (int j = 0; j < 3; ++j) {
      const auto uv = camera.Project(JointOf(kin.arms[static_cast<int>(s)], j));
      EXPECT_TRUE(uv.has_value());
      Eigen::Vector2d px = *uv;
      if (noise_px > 0.0) px += Eigen::Vector2d(noise(*rng), noise(*rng));
      out.push_back({s, j, px});
    }
  }
  return out;
}

struct Placement {
  const char* name;
  Eigen::Vector3d eye;
  Eigen::Vector3d target;
};

const std::vector<Placement> kPlacements = {
    {"front", {0.0, 0.05, 2.4}, {0.0, 0.05, 0.0}},
    {"right and above", {1.2, 0.9, 2.0}, {0.0, -0.1, 0.0}},
    {"from the side", {2.6, 0.2, 0.6}, {0.0, -0.1, 0.0}},
    {"from below, close", {-0.4, -0.9, 1.5}, {0.0, 0.0, 0.0}},
};

TEST(CameraPose, ExactJointsGiveTheCamera) {
  const Model model;
  for (const Placement& at : kPlacements) {
    const Camera truth = Camera::LookAt(640, 480, 525.0, at.eye, at.target,
                                        Eigen::Vector3d::UnitY());
    const auto joints = Project(model, ArmsPose(), truth, 0.0, nullptr);
    const CameraPoseFit fit = FitCameraPose(model, ArmsPose(), truth, joints,
                                            "init.yaml", "joints_px");
    EXPECT_LT(fit.rms_px, 1e-6) << at.name;
    const Eigen::Isometry3d d =
        fit.camera_from_world * truth.camera_from_world.inverse();
    EXPECT_LT(Eigen::AngleAxisd(d.linear()).angle() / kDeg, 1e-5) << at.name;
    EXPECT_LT(d.translation().norm(), 1e-6) << at.name;
    EXPECT_GT(fit.runner_up_rms_px, 1.0) << at.name;
  }
}

TEST(CameraPose, ClickedJointsGiveTheCameraClosely) {
  const Model model;
  std::mt19937 rng(7);
  for (const Placement& at : kPlacements) {
    const Camera truth = Camera::LookAt(640, 480, 525.0, at.eye, at.target,
                                        Eigen::Vector3d::UnitY());
    // Joints clicked within about 2 px.
    const auto joints = Project(model, ArmsPose(), truth, 2.0, &rng);
    const CameraPoseFit fit = FitCameraPose(model, ArmsPose(), truth, joints,
                                            "init.yaml", "joints_px");
    EXPECT_LT(fit.rms_px, 4.0) << at.name;
    // Over 30 draws of the noise: at most 3.2 px, the eye 0.25 m off and
    // the rotation 5.8 deg (median 0.04-0.11 m).
    const Eigen::Vector3d eye = -(fit.camera_from_world.linear().transpose() *
                                  fit.camera_from_world.translation());
    EXPECT_LT((eye - at.eye).norm(), 0.3) << at.name;
    EXPECT_LT(Eigen::AngleAxisd(fit.camera_from_world.linear() *
                                truth.camera_from_world.linear().transpose())
                  .angle(),
              8.0 * kDeg)
        << at.name;
  }
}

TEST(CameraPose, TooFewOrCollinearJointsAreRefused) {
  const Model model;
  const Camera camera = Camera::Default();
  auto joints = Project(model, ArmsPose(), camera, 0.0, nullptr);
  joints.resize(3);
  EXPECT_THROW(FitCameraPose(model, ArmsPose(), camera, joints, "init.yaml",
                             "joints_px"),
               InputError);
  // One straight arm: shoulder, elbow, wrist and hand tip on a line.
  Pose straight = ArmsPose();
  straight[3] = 0.0;
  const Kinematics kin = ForwardKinematics(model, straight);
  std::vector<JointPixel> line;
  for (int j = 0; j < 4; ++j) {
    line.push_back({Side::kRight, j, *camera.Project(JointOf(kin.arms[0], j))});
  }
  try {
    FitCameraPose(model, straight, camera, line, "init.yaml", "joints_px");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joints_px"), std::string::npos);
  }
}

}  // namespace
}  // namespace qmocap::pf
