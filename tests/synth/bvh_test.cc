// BVH retargeting: hand-written clips whose joint rotations are known are
// retargeted back to those angles; both CMU joint namings work by changing
// only the mapping; a bad mapping is an error naming the key.
#include "synth/bvh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/synth/bvh_clips.h"
#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"

namespace qmocap::synth {
namespace {

namespace fs = std::filesystem;
using testing::Channels;
using testing::ElbowRotation;
using testing::kDeg;
using testing::KnownPoses;
using testing::ShoulderRotation;

struct Naming {
  std::string shoulder, elbow, wrist;
};
const Naming kCmuShoulder{"Shoulder", "Elbow", "Wrist"};  // RightShoulder...
const Naming kCmuArm{"Arm", "ForeArm", "Hand"};           // RightArm...

// A small skeleton: Hips -> Spine -> {Right,Left}<shoulder> -> <elbow> ->
// <wrist>. `poses` holds one 8-DOF pose per frame; the whole body is turned
// by `yaw_deg` about the vertical (the retargeting must not care).
std::string MakeBvh(const Naming& n, const std::vector<Pose>& poses,
                    double yaw_deg, bool t_pose_rest) {
  std::ostringstream b;
  b.precision(10);
  auto arm = [&](const std::string& side, double x) {
    // With a T-pose rest the bones point sideways; the joint rotation then
    // includes the turn from the sideways rest to hanging down.
    const std::string off =
        t_pose_rest ? std::to_string(x > 0 ? 3.0 : -3.0) + " 0 0" : "0 -3 0";
    const std::string off2 =
        t_pose_rest ? std::to_string(x > 0 ? 2.5 : -2.5) + " 0 0" : "0 -2.5 0";
    b << "    JOINT " << side << n.shoulder << "\n    {\n      OFFSET " << x
      << " 1 0\n      CHANNELS 3 Zrotation Yrotation Xrotation\n"
      << "      JOINT " << side << n.elbow << "\n      {\n        OFFSET "
      << off << "\n        CHANNELS 3 Zrotation Yrotation Xrotation\n"
      << "        JOINT " << side << n.wrist << "\n        {\n          OFFSET "
      << off2 << "\n          CHANNELS 3 Zrotation Yrotation Xrotation\n"
      << "          End Site\n          {\n            OFFSET 0 -1 0\n         "
         " }\n"
      << "        }\n      }\n    }\n";
  };
  b << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
    << "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation "
       "Xrotation\n"
    << "  JOINT Spine\n  {\n    OFFSET 0 5 0\n    CHANNELS 3 Zrotation "
       "Yrotation Xrotation\n";
  arm("Right", -2.0);
  arm("Left", 2.0);
  b << "  }\n}\nMOTION\nFrames: " << poses.size() << "\nFrame Time: 0.05\n";
  for (const Pose& p : poses) {
    b << "0 30 0 0 " << yaw_deg << " 0 0 0 0";  // root Z Y X: yaw in Y; spine
    for (Side side : {Side::kRight, Side::kLeft}) {
      const int d = FirstDof(side);
      Eigen::Matrix3d shoulder =
          ShoulderRotation(side, p[d], p[d + 1], p[d + 2]);
      if (t_pose_rest) {
        // Rest bone along +-x; rotate it to -y first.
        const double s = side == Side::kRight ? -1.0 : 1.0;
        shoulder = shoulder *
                   Eigen::AngleAxisd(-s * M_PI / 2, Eigen::Vector3d::UnitZ())
                       .toRotationMatrix();
      }
      Eigen::Matrix3d elbow = ElbowRotation(p[d + 3]);
      if (t_pose_rest) {
        const double s = side == Side::kRight ? -1.0 : 1.0;
        const Eigen::Matrix3d rest =
            Eigen::AngleAxisd(-s * M_PI / 2, Eigen::Vector3d::UnitZ())
                .toRotationMatrix();
        elbow = rest.transpose() * elbow * rest;
      }
      b << " " << Channels(shoulder) << " " << Channels(elbow) << " 0 0 0";
    }
    b << "\n";
  }
  std::string text = b.str();
  return text;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  return testing::WriteTestFile("qmocap_synth_bvh_test", name, text);
}

BvhMotion Mapping(const std::string& file, const Naming& n) {
  BvhMotion m;
  m.file = file;
  m.arms[0] = {"Right" + n.shoulder, "Right" + n.elbow, "Right" + n.wrist, 3};
  m.arms[1] = {"Left" + n.shoulder, "Left" + n.elbow, "Left" + n.wrist, 4};
  m.root = "Hips";
  return m;
}

void ExpectRetargets(const Naming& n, double yaw_deg, bool t_pose) {
  const std::vector<Pose> poses = KnownPoses();
  const std::string file =
      WriteFile("known.bvh", MakeBvh(n, poses, yaw_deg, t_pose));
  const BvhClip clip = BvhClip::Load(file);
  const Model model;
  // 20 Hz clip sampled at 20 Hz: frame k is pose k.
  const RetargetedClip r =
      RetargetClip(clip, Mapping(file, n), model, Pose::Zero(), 20.0,
                   static_cast<int>(poses.size()), "scene.yaml");
  ASSERT_EQ(r.poses.size(), poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    for (int d = 0; d < kNumDofs; ++d) {
      EXPECT_NEAR(r.poses[k][d] / kDeg, poses[k][d] / kDeg, 0.5)
          << "frame " << k << " " << kDofNames[d];
    }
    EXPECT_LT(r.residual_deg[k], 0.5);
  }
}

TEST(Retarget, KnownRotationsCmuShoulderNaming) {
  ExpectRetargets(kCmuShoulder, 0.0, false);
}
TEST(Retarget, KnownRotationsCmuArmNaming) {
  ExpectRetargets(kCmuArm, 0.0, false);
}
TEST(Retarget, BodyTurnedAwayDoesNotMatter) {
  ExpectRetargets(kCmuShoulder, 70.0, false);
}
TEST(Retarget, TPoseRestSkeleton) { ExpectRetargets(kCmuArm, -35.0, true); }

TEST(Retarget, StraightElbowHoldsTheRotation) {
  // d_u straight down, forearm continuing: the elbow plane is undefined.
  const ArmAngles a =
      RetargetArm(Side::kRight, {0, -1, 0}, {0, -1, 0}, {0.1, 0.2, 0.3, 0.4});
  EXPECT_NEAR(a.elbow, 0.0, 1e-9);
  EXPECT_NEAR(a.rot, 0.3, 1e-9);
  EXPECT_NEAR(a.flex, 0.0, 1e-9);
  EXPECT_NEAR(a.abd, 0.0, 1e-9);
}

TEST(Retarget, ArmStraightOutSidewaysKeepsFlexAndFitsTheDirections) {
  // abd = 90 deg: flex and rot are one rotation; any split fits the
  // directions, the previous flex is kept.
  const Eigen::Vector3d u(1, 0, 0), f(0.5, 0.0, 0.8);
  const ArmAngles a = RetargetArm(Side::kLeft, u, f, {0.4, 1.5, 0.0, 0.5});
  EXPECT_NEAR(a.flex, 0.4, 1e-9);
  Pose p = Pose::Zero();
  p.segment<4>(4) << a.flex, a.abd, a.rot, a.elbow;
  const Kinematics kin = ForwardKinematics(Model(), p);
  const ArmJoints& j = kin.arms[1];
  EXPECT_NEAR((j.elbow - j.shoulder).normalized().dot(u.normalized()), 1.0,
              1e-9);
  EXPECT_NEAR((j.wrist - j.elbow).normalized().dot(f.normalized()), 1.0, 1e-9);
}

TEST(Retarget, JointLimitsAreAppliedAndReported) {
  Pose p = Pose::Zero();
  p[Index(Dof::kRElbowFlex)] = 10 * kDeg;
  p[Index(Dof::kRShoulderAbd)] = -80 * kDeg;  // beyond the -40 deg limit
  const std::string file =
      WriteFile("limit.bvh", MakeBvh(kCmuShoulder, {p, p}, 0.0, false));
  const RetargetedClip r =
      RetargetClip(BvhClip::Load(file), Mapping(file, kCmuShoulder), Model(),
                   Pose::Zero(), 20.0, 2, "scene.yaml");
  EXPECT_NEAR(r.poses[0][Index(Dof::kRShoulderAbd)], Model().limits[1].min,
              1e-12);
  EXPECT_GT(r.report.max_residual_deg, 30.0);
  EXPECT_EQ(r.report.clamped_frames, 2);
}

TEST(Retarget, BadMappingNamesTheKeyAndTheJoints) {
  const std::string file =
      WriteFile("names.bvh", MakeBvh(kCmuShoulder, KnownPoses(), 0, false));
  try {
    RetargetClip(BvhClip::Load(file), Mapping(file, kCmuArm), Model(),
                 Pose::Zero(), 20.0, 2, "scene.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("scene.yaml:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("motion.mapping.right.shoulder"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("RightArm"), std::string::npos) << msg;
    EXPECT_NE(msg.find("RightShoulder"), std::string::npos) << msg;  // listed
  }
}

TEST(Retarget, CmuClipsRetargetWithSmallResidual) {
  const fs::path file =
      fs::path(QMOCAP_SOURCE_DIR) / "scenes" / "motion" / "cmu_102_01.bvh";
  BvhMotion m = Mapping(file.string(), kCmuShoulder);
  const BvhClip clip = BvhClip::Load(file.string());
  EXPECT_NEAR(clip.duration_s(), 276 / 120.0, 1e-3);
  const RetargetedClip r =
      RetargetClip(clip, m, Model(), Pose::Zero(), 15.0, 30, "s.yaml");
  EXPECT_EQ(r.poses.size(), 30u);
  // The model's arm reaches every direction but the limits; residual small.
  EXPECT_LT(r.report.mean_residual_deg, 5.0);
  for (const Pose& p : r.poses) EXPECT_TRUE(p.allFinite());
}

TEST(BvhClip, MissingFileIsAnInputError) {
  EXPECT_THROW(BvhClip::Load("/nonexistent/clip.bvh"), InputError);
}

}  // namespace
}  // namespace qmocap::synth
