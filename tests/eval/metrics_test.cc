#include "eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/eval/eval_test_util.h"
#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"

namespace qmocap::eval {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kRElbow = Index(Dof::kRElbowFlex);
constexpr int kLElbow = Index(Dof::kLElbowFlex);
// Scored joint indices (metrics.h order).
constexpr int kRElbowJoint = 0, kRWristJoint = 1, kRHandTipJoint = 2;

Metrics Score(const PoseTable& gt, const PoseTable& est,
              const EvalOptions& options = {}, const Model& model = {}) {
  return ComputeMetrics(model, Camera::Default(320, 240), gt, est, nullptr,
                        options);
}

TEST(WrapAngle, CrossesThePiBoundaryTheShortWay) {
  EXPECT_NEAR(WrapAngle(179 * kDeg - (-179 * kDeg)), -2 * kDeg, 1e-12);
  EXPECT_NEAR(WrapAngle(-179 * kDeg - 179 * kDeg), 2 * kDeg, 1e-12);
  EXPECT_NEAR(WrapAngle(2 * std::numbers::pi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(-0.3), -0.3, 1e-15);
}

TEST(ComputeStats, MatchesHandComputedValues) {
  const ErrorStats s = ComputeStats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.85);  // rank 0.95 * 3 = 2.85 between 3 and 4
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(ComputeStats, EmptyIsNaNNotZero) {
  const ErrorStats s = ComputeStats({});
  EXPECT_EQ(s.count, 0);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.max));
}

TEST(ComputeMetrics, PerfectEstimateHasNoError) {
  const PoseTable gt = testing::SmoothMotion(30);
  const Metrics m = Score(gt, gt);
  EXPECT_EQ(m.scored_frames, 30);
  EXPECT_DOUBLE_EQ(m.mae_deg, 0.0);
  EXPECT_DOUBLE_EQ(m.mpjpe_mm, 0.0);
  EXPECT_DOUBLE_EQ(m.reproj_px, 0.0);
  EXPECT_DOUBLE_EQ(m.pck_3d, 1.0);
  EXPECT_DOUBLE_EQ(m.pck_2d, 1.0);
  EXPECT_EQ(m.lost_frames, 0);
  EXPECT_EQ(m.longest_lost_run, 0);
}

TEST(ComputeMetrics, ElbowOffsetMovesOnlyTheJointsBelowTheElbow) {
  const PoseTable gt = testing::SmoothMotion(40);
  const double delta_deg = 10.0;
  const Metrics m = Score(gt, testing::Perturbed(gt, kRElbow, delta_deg));
  EXPECT_NEAR(m.dofs[kRElbow].abs_error_deg.mean, delta_deg, 1e-9);
  EXPECT_NEAR(m.dofs[kRElbow].abs_error_deg.max, delta_deg, 1e-9);
  EXPECT_NEAR(m.dofs[kRElbow].bias_deg, delta_deg, 1e-9);
  EXPECT_NEAR(m.dofs[0].abs_error_deg.max, 0.0, 1e-12);
  EXPECT_NEAR(m.mae_deg, delta_deg / kNumDofs, 1e-9);
  // A rotation by delta about the elbow moves a point at distance r by the
  // chord 2 r sin(delta / 2).
  const Model model;
  const double chord = 2.0 * std::sin(delta_deg * kDeg / 2.0) * 1000.0;
  EXPECT_NEAR(m.joints[kRElbowJoint].error_mm.max, 0.0, 1e-6);
  EXPECT_NEAR(m.joints[kRWristJoint].error_mm.mean,
              chord * model.arms[0].forearm.length, 1e-6);
  EXPECT_NEAR(
      m.joints[kRHandTipJoint].error_mm.mean,
      chord * (model.arms[0].forearm.length + model.arms[0].hand.length), 1e-6);
  EXPECT_NEAR(
      m.mpjpe_mm,
      chord * (2 * model.arms[0].forearm.length + model.arms[0].hand.length) /
          kNumScoredJoints,
      1e-6);
}

TEST(ComputeMetrics, ReprojectionMatchesProjectionMatrix) {
  const PoseTable gt = testing::SmoothMotion(5);
  const PoseTable est = testing::Perturbed(gt, 0, 15.0);
  const Metrics m = Score(gt, est);
  const Camera camera = Camera::Default(320, 240);
  const Eigen::Matrix<double, 3, 4> P = camera.ProjectionMatrix();
  const Model model;
  for (int f = 0; f < 5; ++f) {
    const Kinematics kg = ForwardKinematics(model, gt.poses[f]);
    const Kinematics ke = ForwardKinematics(model, est.poses[f]);
    const Eigen::Vector3d g = P * kg.arms[0].hand_tip.homogeneous();
    const Eigen::Vector3d e = P * ke.arms[0].hand_tip.homogeneous();
    const double expected = (g.hnormalized() - e.hnormalized()).norm();
    EXPECT_NEAR(m.frames[f].joint_px[kRHandTipJoint], expected, 1e-9);
    EXPECT_GT(expected, 1.0);  // the perturbation is visible
  }
}

TEST(ComputeMetrics, LostFramesAndLongestRun) {
  const PoseTable gt = testing::SmoothMotion(30);
  PoseTable est = gt;
  // 40 deg at the elbow moves the wrist by 2 * 260 * sin(20 deg) = 178 mm.
  for (int f : {10, 11, 12, 13, 14, 20, 21, 22}) {
    est.poses[f][kRElbow] += 40 * kDeg;
  }
  const Metrics m = Score(gt, est);
  EXPECT_EQ(m.lost_frames, 8);
  EXPECT_EQ(m.longest_lost_run, 5);
  EXPECT_NEAR(m.lost_fraction, 8.0 / 30.0, 1e-12);
  EXPECT_TRUE(m.frames[10].lost);
  EXPECT_FALSE(m.frames[15].lost);

  EvalOptions loose;
  loose.lost_wrist_mm = 200.0;
  EXPECT_EQ(Score(gt, est, loose).lost_frames, 0);
}

// A lost frame whose wrists still sit on the true ones in the image is lost
// in depth: the right arm swung back by as much as it is swung forward
// projects almost alike from the front; swung sideways it does not.
TEST(ComputeMetrics, LostInDepthKeepsTheWristsInTheImage) {
  PoseTable gt;
  for (int f = 0; f < 10; ++f) {
    Pose x = Pose::Zero();
    x[Index(Dof::kRShoulderFlex)] = 15 * kDeg;
    gt.frames.push_back(f);
    gt.poses.push_back(x);
  }
  PoseTable est = gt;
  for (int f : {2, 3, 4}) est.poses[f][Index(Dof::kRShoulderFlex)] = -15 * kDeg;
  for (int f : {6, 7}) est.poses[f][Index(Dof::kRShoulderAbd)] = 25 * kDeg;
  const Metrics m = Score(gt, est);
  EXPECT_EQ(m.lost_frames, 5);
  EXPECT_EQ(m.depth_lost_frames, 3);
  for (int f = 0; f < 10; ++f) {
    const bool depth = f >= 2 && f <= 4;
    EXPECT_EQ(m.frames[f].lost_in_depth, depth) << f;
    if (depth) {
      // What makes them so: more than 150 mm off, within 10 px.
      EXPECT_GT(m.frames[f].joint_mm[kRWristJoint], 150.0);
      EXPECT_LE(m.frames[f].joint_px[kRWristJoint], 10.0);
    } else if (m.frames[f].lost) {
      EXPECT_GT(m.frames[f].joint_px[kRWristJoint], 10.0);
    }
  }
  // A tighter image tolerance turns them into plain losses.
  EvalOptions strict;
  strict.pck_2d_px = 1.0;
  EXPECT_EQ(Score(gt, est, strict).depth_lost_frames, 0);
}

TEST(ComputeMetrics, PckThresholdsAreConfigurable) {
  const PoseTable gt = testing::SmoothMotion(20);
  // 10 deg at the elbow: wrist 45.3 mm, hand tip 76.7 mm off.
  const PoseTable est = testing::Perturbed(gt, kRElbow, 10.0);
  EvalOptions options;
  const Metrics m50 = Score(gt, est, options);
  // Of the 6 joints, only the right hand tip is further than 50 mm.
  EXPECT_NEAR(m50.pck_3d, 5.0 / 6.0, 1e-12);
  options.pck_3d_mm = 40.0;
  EXPECT_NEAR(Score(gt, est, options).pck_3d, 4.0 / 6.0, 1e-12);
  options.pck_2d_px = 1e6;
  EXPECT_DOUBLE_EQ(Score(gt, est, options).pck_2d, 1.0);
}

TEST(ComputeMetrics, FixedDofsAndTheirArmAreNotScored) {
  const PoseTable gt = testing::SmoothMotion(20);
  Model model;
  for (int d = 4; d < 8; ++d) model.fixed[d] = true;
  const Metrics m =
      Score(gt, testing::Perturbed(gt, kLElbow, 60.0), EvalOptions{}, model);
  EXPECT_EQ(m.tracked_dofs, 4);
  EXPECT_EQ(m.tracked_joints, 3);
  EXPECT_FALSE(m.dofs[kLElbow].tracked);
  EXPECT_NEAR(m.dofs[kLElbow].abs_error_deg.mean, 60.0, 1e-9);  // still shown
  EXPECT_DOUBLE_EQ(m.mae_deg, 0.0);
  EXPECT_DOUBLE_EQ(m.mpjpe_mm, 0.0);
  EXPECT_EQ(m.lost_frames, 0);  // the left wrist is far off but not tracked
}

TEST(ValidateEstimate, MissingFramesNeedAllowPartial) {
  const PoseTable gt = testing::SmoothMotion(10);
  PoseTable est;
  for (int f : {0, 1, 2, 5, 6, 7, 8, 9}) {
    est.frames.push_back(f);
    est.poses.push_back(gt.poses[f]);
  }
  try {
    ValidateEstimate(gt, est, "estimate.csv", false);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 of 10"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("frame 3"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--allow-partial"), std::string::npos);
  }
  EXPECT_NO_THROW(ValidateEstimate(gt, est, "estimate.csv", true));
  EvalOptions options;
  options.allow_partial = true;
  const Metrics m = Score(gt, est, options);
  EXPECT_EQ(m.missing_frames, 2);
  EXPECT_EQ(m.scored_frames, 8);
  EXPECT_EQ(m.lost_frames, 2);
  EXPECT_EQ(m.longest_lost_run, 2);
  EXPECT_DOUBLE_EQ(m.mae_deg, 0.0);
}

TEST(ValidateEstimate, FrameBeyondTheGroundTruthIsAnError) {
  const PoseTable gt = testing::SmoothMotion(10);
  PoseTable est = gt;
  est.frames.push_back(10);
  est.poses.push_back(gt.poses.back());
  EXPECT_THROW(ValidateEstimate(gt, est, "estimate.csv", true), InputError);
}

TEST(ComputeMetrics, EmptyPartialEstimateIsAllLost) {
  const PoseTable gt = testing::SmoothMotion(6);
  EvalOptions options;
  options.allow_partial = true;
  const Metrics m = Score(gt, PoseTable{}, options);
  EXPECT_EQ(m.lost_frames, 6);
  EXPECT_EQ(m.longest_lost_run, 6);
  EXPECT_TRUE(std::isnan(m.mae_deg));
  EXPECT_TRUE(std::isnan(m.mpjpe_mm));
}

TEST(EvalOptions, CheckNamesTheField) {
  EvalOptions o;
  o.pck_2d_px = -1;
  try {
    o.Check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "pck_2d_px");
  }
}

}  // namespace
}  // namespace qmocap::eval
