// The camera pose from the first frame's joint positions (camera_pose.h).
#include "tracker/pf/camera_pose.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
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

// Every DOF of ArmsPose() 10 deg off, alternating signs.
Pose OffPose() {
  Pose off = ArmsPose();
  for (int d = 0; d < kNumDofs; ++d) off[d] += (d % 2 ? -10 : 10) * kDeg;
  return off;
}

// Shoulders, elbows and wrists (and with `per_arm` 4 hand tips) of both
// arms as `camera` sees them.
std::vector<JointPixel> Project(const Model& model, const Pose& pose,
                                const Camera& camera, double noise_px,
                                std::mt19937* rng, int per_arm = 3) {
  const Kinematics kin = ForwardKinematics(model, pose);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<JointPixel> out;
  for (Side s : kSides) {
    for (int j = 0; j < per_arm; ++j) {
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
  // The shoulders seen nearly end-on: 1 px on the joints moves the fitted
  // shoulder width by about 4 %, so it is not fitted.
  bool shoulders_end_on = false;
};

const std::vector<Placement> kPlacements = {
    {"front", {0.0, 0.05, 2.4}, {0.0, 0.05, 0.0}},
    {"right and above", {1.2, 0.9, 2.0}, {0.0, -0.1, 0.0}},
    {"from the side", {2.6, 0.2, 0.6}, {0.0, -0.1, 0.0}, true},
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

// FitToJoints fitting the lengths, with the pose held (pose_sd 0) or not.
JointFit FitLengths(const Model& model, const Pose& pose, double pose_sd,
                    double length_sd, const Camera& camera, bool refine_camera,
                    std::span<const JointPixel> joints,
                    const std::string& source, const std::string& field) {
  JointFitOptions options;
  options.pose_sd = pose_sd;
  options.length_sd = length_sd;
  options.refine_camera = refine_camera;
  return FitToJoints(model, pose, camera, options, joints, source, field);
}

// All four joints of both arms.
std::vector<JointPixel> AllJoints(const Model& model, const Pose& pose,
                                  const Camera& camera, double noise_px,
                                  std::mt19937* rng) {
  return Project(model, pose, camera, noise_px, rng, kJointsPerArm);
}

Model Scaled(double upper, double fore, double hand, double shoulders = 1.0) {
  Model m;
  m.shoulder_half_width *= shoulders;
  for (ArmDims& arm : m.arms) {
    arm.upper_arm.length *= upper;
    arm.forearm.length *= fore;
    arm.hand.length *= hand;
  }
  return m;
}

TEST(LimbLengths, ExactJointsGiveTheLengths) {
  for (const Placement& at : kPlacements) {
    const Camera camera = Camera::LookAt(640, 480, 525.0, at.eye, at.target,
                                         Eigen::Vector3d::UnitY());
    for (const bool refine_camera : {false, true}) {
      // With the camera refined the shoulder width sets the scale and stays
      // as in the model; with the camera known it is fitted too, unless the
      // shoulders are seen end-on.
      const bool shoulders_fitted = !refine_camera && !at.shoulders_end_on;
      const double shoulders = shoulders_fitted ? 1.08 : 1.0;
      const Model person = Scaled(1.1, 0.92, 1.05, shoulders);
      const auto joints = AllJoints(person, ArmsPose(), camera, 0.0, nullptr);
      Camera start = camera;
      if (refine_camera) {  // the camera placed with the wrong lengths
        start.camera_from_world =
            FitCameraPose(Model{}, ArmsPose(), camera, joints, "i", "j")
                .camera_from_world;
      }
      const JointFit fit = FitLengths(Model{}, ArmsPose(), 0.0, 0.0, start,
                                      refine_camera, joints, "i", "j");
      EXPECT_NEAR(fit.scale[0], 1.1, 1e-6) << at.name << refine_camera;
      EXPECT_NEAR(fit.scale[1], 0.92, 1e-6) << at.name << refine_camera;
      EXPECT_NEAR(fit.scale[2], 1.05, 1e-6) << at.name << refine_camera;
      EXPECT_NEAR(fit.scale[3], shoulders, 1e-6) << at.name << refine_camera;
      EXPECT_EQ(fit.fitted[3], shoulders_fitted) << at.name << refine_camera;
      EXPECT_LT(fit.rms_px, 1e-5);
      EXPECT_NEAR(fit.model.arms[0].forearm.length,
                  person.arms[0].forearm.length, 1e-6);
    }
  }
}

TEST(LimbLengths, ClickedJointsGiveTheLengthsClosely) {
  // Joints marked within 1 px. Over 30 draws of the noise per placement the
  // relative error was at most 2.6 % (upper arm), 4.8 % (forearm), 7.9 %
  // (hand) and 2.2 % (shoulder width), 0.5-1.3 %, 0.9-1.8 %, 1.4-3.1 % and
  // 0.5-0.8 % on average, as the reported sd_1px predicts (0.6-1.1 %,
  // 0.9-1.9 %, 1.7-3.1 %, 0.7-1.0 %); within 2 px about twice that.
  std::mt19937 rng(3);
  for (const Placement& at : kPlacements) {
    const Camera camera = Camera::LookAt(640, 480, 525.0, at.eye, at.target,
                                         Eigen::Vector3d::UnitY());
    const std::array<double, 4> truth = {1.1, 0.92, 1.05,
                                         at.shoulders_end_on ? 1.0 : 1.08};
    const Model person = Scaled(truth[0], truth[1], truth[2], truth[3]);
    const auto joints = AllJoints(person, ArmsPose(), camera, 1.0, &rng);
    const JointFit fit = FitLengths(Model{}, ArmsPose(), 0.0, 0.0, camera,
                                    false, joints, "i", "j");
    EXPECT_EQ(fit.fitted[3], !at.shoulders_end_on) << at.name;
    const std::array<double, 4> bound = {0.04, 0.08, 0.12, 0.04};
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(std::abs(fit.scale[i] - truth[i]) / truth[i], bound[i])
          << at.name << " limb " << i;
      if (fit.fitted[i]) {
        // The error is within 4 sd of what 1 px predicts.
        EXPECT_LT(std::abs(fit.scale[i] - truth[i]), 4.0 * fit.sd_1px[i])
            << at.name << " limb " << i;
      }
    }
    EXPECT_LT(fit.rms_px, 2.0) << at.name;
  }
}

TEST(LimbLengths, AWrongPoseIsRefinedWithTheLengths) {
  // The pose given 10 deg off on every DOF (alternating signs), the joints
  // marked within 1 px.
  const std::array<double, 4> truth = {1.1, 0.92, 1.05, 1.08};
  const Model person = Scaled(truth[0], truth[1], truth[2], truth[3]);
  const Pose off = OffPose();
  const double off_deg = (off - ArmsPose()).cwiseAbs().mean() / kDeg;
  std::mt19937 rng(5);
  double worst = 0.0, worst_with_prior = 0.0;  // relative error of a length
  for (const Placement& at : kPlacements) {
    const Camera camera = Camera::LookAt(640, 480, 525.0, at.eye, at.target,
                                         Eigen::Vector3d::UnitY());
    const auto joints = AllJoints(person, ArmsPose(), camera, 1.0, &rng);
    // Held at the wrong pose the lengths cannot fit the joints (measured:
    // 10-12 px RMS, factors up to 21 % off).
    const JointFit held =
        FitLengths(Model{}, off, 0.0, 0.0, camera, false, joints, "i", "j");
    EXPECT_GT(held.rms_px, 5.0) << at.name;
    EXPECT_EQ(held.pose, off);
    // Refined with them under a 10 deg prior, they do, and the pose comes
    // nearer the truth (measured: 2.0-8.8 deg from it on average). How far
    // each limb points out of the image plane trades off with its length,
    // which the prior leaves open: the error of each factor was within 1.8
    // times its sd_1px (up to 15 % for the forearm seen from the front, sd
    // 12 %).
    const JointFit fit = FitLengths(Model{}, off, 10.0 * kDeg, 0.0, camera,
                                    false, joints, "i", "j");
    EXPECT_LT(fit.rms_px, 2.0) << at.name;
    EXPECT_LT((fit.pose - ArmsPose()).cwiseAbs().mean() / kDeg, off_deg)
        << at.name;
    for (int i = 0; i < 4; ++i) {
      if (!fit.fitted[i]) continue;
      EXPECT_LT(std::abs(fit.scale[i] - truth[i]), 3.0 * fit.sd_1px[i])
          << at.name << " limb " << i;
    }
    // A prior on the lengths as well holds the undetermined ones nearer the
    // model's.
    const JointFit with_prior = FitLengths(Model{}, off, 10.0 * kDeg, 0.1,
                                           camera, false, joints, "i", "j");
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::abs(fit.scale[i] - truth[i]) / truth[i]);
      worst_with_prior =
          std::max(worst_with_prior,
                   std::abs(with_prior.scale[i] - truth[i]) / truth[i]);
    }
  }
  // Measured: 10.7 % instead of 15.5 % at worst over the placements.
  EXPECT_LT(worst_with_prior, worst);
}

TEST(LimbLengths, NothingToFitStillReportsTheJointsError) {
  // Shoulders alone, the camera known: no DOF moves them, so the fit keeps
  // the pose and reports how far the joints are from the model's.
  const Camera camera = Camera::Default();
  auto joints = Project(Model{}, ArmsPose(), camera, 0.0, nullptr);
  std::vector<JointPixel> shoulders;
  for (JointPixel j : joints) {
    if (j.joint != 0) continue;
    j.px += Eigen::Vector2d(3.0, -4.0);  // 5 px off
    shoulders.push_back(j);
  }
  JointFitOptions options;
  options.lengths = false;
  options.pose_sd = 10.0 * kDeg;
  const JointFit fit =
      FitToJoints(Model{}, ArmsPose(), camera, options, shoulders, "i", "j");
  EXPECT_EQ(fit.pose, ArmsPose());
  EXPECT_NEAR(fit.rms_px, 5.0, 1e-9);
  EXPECT_NEAR(fit.max_px, 5.0, 1e-9);
}

TEST(LimbLengths, UnfittableJointsAreRefused) {
  const Camera camera = Camera::Default();
  auto joints = AllJoints(Model{}, ArmsPose(), camera, 0.0, nullptr);
  std::vector<JointPixel> shoulders;
  for (const JointPixel& j : joints) {
    if (j.joint == 0) shoulders.push_back(j);
  }
  EXPECT_THROW(FitLengths(Model{}, ArmsPose(), 0.0, 0.0, camera, false,
                          shoulders, "i", "j"),
               InputError);
  // Joints of a forearm twice as long as any model would allow.
  const auto long_arms =
      AllJoints(Scaled(1.0, 2.0, 1.0), ArmsPose(), camera, 0.0, nullptr);
  try {
    FitLengths(Model{}, ArmsPose(), 0.0, 0.0, camera, false, long_arms,
               "init.yaml", "joints_px");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("forearm"), std::string::npos)
        << e.what();
  }
}

// The camera's downward tilt and roll (camera_pose.h, LevelPrior), degrees.
double TiltDeg(const Eigen::Isometry3d& camera_from_world) {
  return std::asin(-camera_from_world.linear()(2, 1)) / kDeg;
}

// The 640x480 camera of a placement.
Camera CameraAt(const Placement& at) {
  return Camera::LookAt(640, 480, 525.0, at.eye, at.target,
                        Eigen::Vector3d::UnitY());
}

// What qmocap-track does with a camera file without a pose: the camera
// placed from `joints` at `pose` (with `level`), then refined with the pose
// under a 10 deg prior.
JointFit PlaceAndFit(const Camera& intrinsics, const Pose& pose,
                     const LevelPrior& level,
                     std::span<const JointPixel> joints) {
  Camera start = intrinsics;
  start.camera_from_world =
      FitCameraPose(Model{}, pose, intrinsics, joints, "i", "j", level)
          .camera_from_world;
  JointFitOptions options;
  options.lengths = false;
  options.pose_sd = 10.0 * kDeg;
  options.refine_camera = true;
  options.level = level;
  return FitToJoints(Model{}, pose, start, options, joints, "i", "j");
}

TEST(CameraPose, ALevelPriorAndTheFittedPoseUndoAWrongPose) {
  // The pose given 10 deg off on every DOF, the joints exact: the camera
  // placed at that pose is turned to make up for it, and the tracker would
  // start from a pose and camera that both are wrong. Fitting the pose with
  // the camera, and the camera's known tilt, bring both back.
  const Pose off = OffPose();
  double placed_off = 0.0, fit_off = 0.0;  // tilt errors, degrees
  for (const Placement& at : kPlacements) {
    const Camera truth = CameraAt(at);
    const double tilt = TiltDeg(truth.camera_from_world);
    const auto joints =
        Project(Model{}, ArmsPose(), truth, 0.0, nullptr, kJointsPerArm);
    const CameraPoseFit placed =
        FitCameraPose(Model{}, off, truth, joints, "i", "j");
    const JointFit fit = PlaceAndFit(
        truth, off, LevelPrior{tilt * kDeg, 0.0, 3.0 * kDeg}, joints);
    // Measured: the placed camera's tilt 1.2-14.9 deg off (30.5 in all),
    // the fitted one's 0.1-1.5 (2.8), the pose 1.7-5.4 deg from the truth
    // on average, 0.3 px RMS.
    placed_off += std::abs(TiltDeg(placed.camera_from_world) - tilt);
    fit_off += std::abs(TiltDeg(fit.camera_from_world) - tilt);
    EXPECT_LT(std::abs(TiltDeg(fit.camera_from_world) - tilt), 2.5) << at.name;
    EXPECT_LT((fit.pose - ArmsPose()).cwiseAbs().mean() / kDeg, 7.0) << at.name;
    EXPECT_LT(fit.rms_px, 1.0) << at.name;
    EXPECT_GT(placed.rms_px, 3.0) << at.name;
  }
  EXPECT_LT(fit_off, 0.25 * placed_off);
}

double PanDeg(const Eigen::Isometry3d& camera_from_world) {
  const Eigen::Matrix3d& r = camera_from_world.linear();
  return std::atan2(-r(2, 0), -r(2, 2)) / kDeg;
}

TEST(CameraPose, APanPriorHoldsTheCameraRoundThePerson) {
  // As above, with the pan known as well: the camera's direction about the
  // vertical comes back to within a degree or two of the truth.
  const Pose off = OffPose();
  double with_pan = 0.0, without = 0.0;  // pan errors, degrees
  for (const Placement& at : kPlacements) {
    const Camera truth = CameraAt(at);
    const double pan = PanDeg(truth.camera_from_world);
    const auto joints =
        Project(Model{}, ArmsPose(), truth, 0.0, nullptr, kJointsPerArm);
    LevelPrior level{TiltDeg(truth.camera_from_world) * kDeg, 0.0, 3.0 * kDeg};
    const JointFit no_pan = PlaceAndFit(truth, off, level, joints);
    level.pan = pan * kDeg;
    level.pan_sd = 5.0 * kDeg;
    const JointFit fit = PlaceAndFit(truth, off, level, joints);
    // Measured: 0.15-1.5 deg off with the pan prior (2.3 in all), 0.15-2.7
    // without (4.4).
    with_pan += std::abs(PanDeg(fit.camera_from_world) - pan);
    without += std::abs(PanDeg(no_pan.camera_from_world) - pan);
    EXPECT_LT(std::abs(PanDeg(fit.camera_from_world) - pan), 2.0) << at.name;
  }
  EXPECT_LT(with_pan, without);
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
