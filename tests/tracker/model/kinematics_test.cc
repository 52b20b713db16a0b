// Forward kinematics against hand-computed joint positions, and the quadric
// transform of section II-A.
#include "tracker/model/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "test_scene.h"
#include "tracker/model/quadric.h"

namespace qmocap {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

#define EXPECT_VEC_NEAR(a, b, tol)   \
  EXPECT_LT(((a) - (b)).norm(), tol) \
      << "got " << (a).transpose() << " expected " << (b).transpose()

// HandCentre against the middle of the hand part's axis of the whole
// chain, on random poses, with arms of different hands.
TEST(HandCentre, MatchesTheKinematicChain) {
  Model model;
  model.arms[1].hand.length = 0.15;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  for (int k = 0; k < 20; ++k) {
    Pose pose;
    for (int d = 0; d < kNumDofs; ++d) pose[d] = angle(rng);
    const Kinematics kin = ForwardKinematics(model, pose);
    for (Side s : kSides) {
      const double half = 0.5 * model.arms[static_cast<int>(s)].hand.length;
      const Eigen::Vector3d expected =
          kin.world_from_part[Index(Hand(s))] * Eigen::Vector3d(0, 0, half);
      EXPECT_VEC_NEAR(
          HandCentre(model, s, pose.segment<kDofsPerArm>(FirstDof(s))),
          expected, 1e-12);
    }
  }
}

class ArmKinematics : public ::testing::TestWithParam<Side> {
 protected:
  const Model model_;
  Side side() const { return GetParam(); }
  double sign() const { return side() == Side::kRight ? -1.0 : 1.0; }
  const ArmDims& arm() const { return model_.arms[static_cast<int>(side())]; }
  Pose PoseWith(double flex, double abd, double rot, double elbow) const {
    Pose p = Pose::Zero();
    const int d = FirstDof(side());
    p[d] = flex;
    p[d + 1] = abd;
    p[d + 2] = rot;
    p[d + 3] = elbow;
    return p;
  }
  const ArmJoints& Joints(const Kinematics& k) const {
    return k.arms[static_cast<int>(side())];
  }
};

TEST_P(ArmKinematics, ZeroPoseHangsStraightDown) {
  const Kinematics k = ForwardKinematics(model_, Pose::Zero());
  const ArmJoints& j = Joints(k);
  const Eigen::Vector3d s(sign() * model_.shoulder_half_width, 0.0, 0.0);
  EXPECT_VEC_NEAR(j.shoulder, s, 1e-12);
  const double lu = arm().upper_arm.length;
  const double lf = arm().forearm.length;
  const double lh = arm().hand.length;
  EXPECT_VEC_NEAR(j.elbow, s + Eigen::Vector3d(0, -lu, 0), 1e-12);
  EXPECT_VEC_NEAR(j.wrist, s + Eigen::Vector3d(0, -lu - lf, 0), 1e-12);
  EXPECT_VEC_NEAR(j.hand_tip, s + Eigen::Vector3d(0, -lu - lf - lh, 0), 1e-12);
}

TEST_P(ArmKinematics, AbductionRaisesTheArmSideways) {
  const Kinematics k = ForwardKinematics(model_, PoseWith(0, kHalfPi, 0, 0));
  const ArmJoints& j = Joints(k);
  const double lu = arm().upper_arm.length;
  const double lf = arm().forearm.length;
  EXPECT_VEC_NEAR(j.elbow, j.shoulder + Eigen::Vector3d(sign() * lu, 0, 0),
                  1e-12);
  EXPECT_VEC_NEAR(
      j.wrist, j.shoulder + Eigen::Vector3d(sign() * (lu + lf), 0, 0), 1e-12);
}

TEST_P(ArmKinematics, FlexionSwingsTheArmForward) {
  const Kinematics k = ForwardKinematics(model_, PoseWith(kHalfPi, 0, 0, 0));
  const ArmJoints& j = Joints(k);
  EXPECT_VEC_NEAR(j.elbow,
                  j.shoulder + Eigen::Vector3d(0, 0, arm().upper_arm.length),
                  1e-12);
}

TEST_P(ArmKinematics, ElbowAtNinetyDegreesPointsTheForearmForward) {
  for (double abd : {0.0, kHalfPi}) {
    const Kinematics k =
        ForwardKinematics(model_, PoseWith(0, abd, 0, kHalfPi));
    const ArmJoints& j = Joints(k);
    EXPECT_VEC_NEAR(
        j.wrist, j.elbow + Eigen::Vector3d(0, 0, arm().forearm.length), 1e-12);
    EXPECT_VEC_NEAR(j.hand_tip,
                    j.wrist + Eigen::Vector3d(0, 0, arm().hand.length), 1e-12);
  }
}

TEST_P(ArmKinematics, InternalRotationTurnsTheBentForearmAcrossTheBody) {
  const Kinematics k =
      ForwardKinematics(model_, PoseWith(0, 0, kHalfPi, kHalfPi));
  const ArmJoints& j = Joints(k);
  EXPECT_VEC_NEAR(j.elbow,
                  j.shoulder + Eigen::Vector3d(0, -arm().upper_arm.length, 0),
                  1e-12);
  EXPECT_VEC_NEAR(
      j.wrist, j.elbow + Eigen::Vector3d(-sign() * arm().forearm.length, 0, 0),
      1e-12);
}

TEST_P(ArmKinematics, PartFramesRunAlongTheLimbs) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Kinematics k =
        ForwardKinematics(model_, test::RandomPose(model_, rng));
    const ArmJoints& j = Joints(k);
    const auto& w = k.world_from_part;
    EXPECT_VEC_NEAR(w[Index(UpperArm(side()))] * Eigen::Vector3d::Zero(),
                    j.shoulder, 1e-12);
    EXPECT_VEC_NEAR(w[Index(UpperArm(side()))] *
                        Eigen::Vector3d(0, 0, arm().upper_arm.length),
                    j.elbow, 1e-12);
    EXPECT_VEC_NEAR(
        w[Index(Forearm(side()))] * Eigen::Vector3d(0, 0, arm().forearm.length),
        j.wrist, 1e-12);
    EXPECT_VEC_NEAR(
        w[Index(Hand(side()))] * Eigen::Vector3d(0, 0, arm().hand.length),
        j.hand_tip, 1e-12);
    for (const auto& t : w) {
      EXPECT_TRUE((t.linear() * t.linear().transpose())
                      .isApprox(Eigen::Matrix3d::Identity(), 1e-12));
      EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-12);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothArms, ArmKinematics,
                         ::testing::Values(Side::kRight, Side::kLeft),
                         [](const ::testing::TestParamInfo<Side>& p) {
                           return p.param == Side::kRight ? "Right" : "Left";
                         });

TEST(BodyKinematics, TorsoHangsDownAndHeadPointsUp) {
  const Model model;
  const Kinematics k = ForwardKinematics(model, Pose::Zero());
  const auto& torso = k.world_from_part[Index(PartId::kTorso)];
  const auto& head = k.world_from_part[Index(PartId::kHead)];
  EXPECT_VEC_NEAR(torso * Eigen::Vector3d::Zero(),
                  Eigen::Vector3d(0, model.torso.top, 0), 1e-12);
  EXPECT_VEC_NEAR(
      torso * Eigen::Vector3d(0, 0, model.torso.body.length),
      Eigen::Vector3d(0, model.torso.top - model.torso.body.length, 0), 1e-12);
  EXPECT_VEC_NEAR(
      head * Eigen::Vector3d(0, 0, model.head.body.length),
      Eigen::Vector3d(
          0, model.torso.top + model.head.neck + model.head.body.length, 0),
      1e-12);
}

// Q' = T^-T Q T^-1 keeps moved surface points on the moved surface and keeps
// the plane-pair inequality of eq. (2).
TEST(QuadricTransform, MovedSurfacePointsStayOnTheMovedSurface) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const PartShape& shape :
       {test::TestCone(), test::TestCylinder(), test::TestEllipticCone(),
        test::TestEllipsoid()}) {
    const TruncatedQuadric q = QuadricInPart(shape);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
      t.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng))
                       .normalized()
                       .toRotationMatrix();
      t.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng));
      const TruncatedQuadric moved = TransformQuadric(q, t.matrix());
      for (const Eigen::Vector3d& x : test::SurfacePoints(shape, 24)) {
        const Eigen::Vector4d xh = x.homogeneous();
        const Eigen::Vector4d yh = (t * x).homogeneous();
        // The sample is on the surface in the part frame ...
        const bool on_lateral = std::abs(xh.dot(q.Q * xh)) < 1e-12;
        EXPECT_NEAR(yh.dot(moved.Q * yh), xh.dot(q.Q * xh), 1e-12);
        if (on_lateral) {
          EXPECT_NEAR(yh.dot(moved.Q * yh), 0.0, 1e-12);
        }
        EXPECT_NEAR(yh.dot(moved.Pi * yh), xh.dot(q.Pi * xh), 1e-12);
        if (shape.type == ShapeType::kCone) {
          EXPECT_LE(yh.dot(moved.Pi * yh), 1e-12);
        }
      }
      // A point off the surface stays off it.
      const Eigen::Vector4d out(0.5, 0.0, 0.1, 1.0);
      const Eigen::Vector4d out_moved = (t * out.head<3>()).homogeneous();
      EXPECT_GT(out_moved.dot(moved.Q * out_moved), 1e-3);
    }
  }
}

TEST(QuadricInPart, SurfaceMatchesTheShape) {
  for (const PartShape& shape :
       {test::TestCone(), test::TestEllipticCone(), test::TestEllipsoid()}) {
    const TruncatedQuadric q = QuadricInPart(shape);
    for (const Eigen::Vector3d& x : test::HullPoints(shape, 36)) {
      EXPECT_NEAR(x.homogeneous().dot(q.Q * x.homogeneous()), 0.0, 1e-12);
    }
    // The axis is inside (negative).
    const Eigen::Vector4d axis(0.0, 0.0, shape.dims.length / 2, 1.0);
    EXPECT_LT(axis.dot(q.Q * axis), 0.0);
  }
}

}  // namespace
}  // namespace qmocap
