// Hidden-line removal (section III-B) against a software z-buffer of the
// tessellated parts: every kept sub-piece must be unoccluded and every removed
// one occluded, except within 1 px of crossings and of other parts' edges.
#include "tracker/model/hidden_lines.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "test_scene.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/projection.h"
#include "tracker/model/quadric.h"

namespace qmocap {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct ZBufferStats {
  int visible_samples = 0;
  int hidden_samples = 0;
  int visible_but_occluded = 0;  // errors
  int hidden_but_free = 0;       // errors
  std::string first_error;
};

// The depth of the nearest part other than `part` at pixel (u, v).
float OtherDepth(const std::array<test::DepthImage, kNumParts>& depth, int part,
                 int u, int v) {
  float best = std::numeric_limits<float>::infinity();
  for (int q = 0; q < kNumParts; ++q) {
    if (q != part) best = std::min(best, depth[q].At(u, v));
  }
  return best;
}

ZBufferStats CompareWithZBuffer(const Model& model, const Pose& pose,
                                const Camera& camera) {
  ZBufferStats stats;
  const Kinematics kin = ForwardKinematics(model, pose);
  ModelProjector projector(model);
  ProjectedModel out;
  projector.Project(kin, camera, &out);
  const std::vector<OutlinePiece>& pieces = projector.last_pieces();
  HiddenLineRemover remover;
  std::vector<ContourSegment> visible;
  std::array<double, kNumParts> lengths{};
  std::vector<SubPiece> subs;
  remover.Run(pieces, projector.last_solids(), projector.options().near_m,
              IntersectionMethod::kBruteForce, &visible, &lengths, &subs);
  // The projector's own result is the same.
  EXPECT_EQ(visible.size(), out.visible.size());

  const auto shapes = model.Shapes();
  std::array<test::DepthImage, kNumParts> depth;
  for (int p = 0; p < kNumParts; ++p) {
    depth[p] = {camera.width, camera.height,
                std::vector<float>(camera.width * camera.height,
                                   std::numeric_limits<float>::infinity())};
    test::RasterisePart(shapes[p],
                        camera.camera_from_world * kin.world_from_part[p],
                        camera.K, 0.01, &depth[p]);
  }
  constexpr double kDepthTol = 0.003;  // metres
  for (const SubPiece& sub : subs) {
    const OutlinePiece& s = pieces[sub.parent];
    const double length = (s.b - s.a).norm();
    const double sub_length = length * (sub.t1 - sub.t0);
    if (sub_length < 3.0) continue;
    // Samples every pixel, at least 1 px from the sub-piece's ends.
    for (double d = 1.0; d <= sub_length - 1.0; d += 1.0) {
      const double t = sub.t0 + d / length;
      const Eigen::Vector2d p = s.a + t * (s.b - s.a);
      const int u = static_cast<int>(std::lround(p.x()));
      const int v = static_cast<int>(std::lround(p.y()));
      if (u < 1 || v < 1 || u >= camera.width - 1 || v >= camera.height - 1) {
        continue;
      }
      const double za = s.a_in_camera.z();
      const double zb = s.b_in_camera.z();
      const double w = t * za / ((1.0 - t) * zb + t * za);
      const double z =
          (s.a_in_camera + w * (s.b_in_camera - s.a_in_camera)).z();
      int occluded = 0;
      int free = 0;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const float o = OtherDepth(depth, s.part, u + du, v + dv);
          if (o < z - kDepthTol) ++occluded;
          if (o > z + kDepthTol) ++free;
        }
      }
      std::ostringstream where;
      where << "part " << kPartNames[s.part] << " piece " << sub.parent
            << " at (" << p.x() << ", " << p.y() << ") z " << z;
      if (sub.visible) {
        ++stats.visible_samples;
        if (occluded == 9) {
          ++stats.visible_but_occluded;
          if (stats.first_error.empty()) {
            stats.first_error = "kept but occluded: " + where.str();
          }
        }
      } else {
        ++stats.hidden_samples;
        if (free == 9) {
          ++stats.hidden_but_free;
          if (stats.first_error.empty()) {
            stats.first_error = "removed but free: " + where.str();
          }
        }
      }
    }
  }
  return stats;
}

Pose MakePose(std::initializer_list<double> deg) {
  Pose p = Pose::Zero();
  int i = 0;
  for (double d : deg) p[i++] = d * kDeg;
  return p;
}

struct NamedPose {
  const char* name;
  Pose pose;
};

class HiddenLinesZBuffer : public ::testing::TestWithParam<NamedPose> {};

TEST_P(HiddenLinesZBuffer, AgreesWithSoftwareZBuffer) {
  const Model model;
  const ZBufferStats s =
      CompareWithZBuffer(model, GetParam().pose, Camera::Default());
  EXPECT_EQ(s.visible_but_occluded, 0) << s.first_error;
  EXPECT_EQ(s.hidden_but_free, 0) << s.first_error;
  EXPECT_GT(s.visible_samples, 500);
}

// Order: r flex, abd, rot, elbow, l flex, abd, rot, elbow (degrees).
INSTANTIATE_TEST_SUITE_P(
    Poses, HiddenLinesZBuffer,
    ::testing::Values(
        NamedPose{"ArmsDown", MakePose({0, 0, 0, 0, 0, 0, 0, 0})},
        NamedPose{"ForearmsAcrossTheChest",
                  MakePose({30, 10, 80, 100, 30, 10, 80, 100})},
        NamedPose{"HandInFrontOfTheFace",
                  MakePose({150, 0, 30, 60, 0, 0, 0, 0})},
        NamedPose{"ArmsRaisedSideways", MakePose({0, 90, 0, 0, 0, 90, 0, 90})},
        NamedPose{"ArmReachingForward", MakePose({90, 0, 0, 0, 60, 20, 0, 45})},
        NamedPose{"ForearmBehindTheTorso",
                  MakePose({-50, 10, -60, 120, -40, 0, -80, 140})},
        NamedPose{"ArmsOverTheHead",
                  MakePose({170, 10, 0, 30, 160, 20, 0, 60})}),
    [](const ::testing::TestParamInfo<NamedPose>& p) {
      return std::string(p.param.name);
    });

// The hidden pieces are really checked: a pose with a lot of occlusion.
TEST(HiddenLines, OcclusionIsExercised) {
  const Model model;
  const ZBufferStats s = CompareWithZBuffer(
      model, MakePose({30, 10, 80, 100, 30, 10, 80, 100}), Camera::Default());
  EXPECT_GT(s.hidden_samples, 100);
}

// Random poses seen from random cameras.
TEST(HiddenLines, RandomPosesAgreeWithSoftwareZBuffer) {
  const Model model;
  std::mt19937_64 rng(99);
  int visible = 0;
  int hidden = 0;
  int errors = 0;
  std::string first;
  for (int trial = 0; trial < 16; ++trial) {
    const Pose pose = test::RandomPose(model, rng);
    const Camera camera =
        trial % 2 == 0 ? Camera::Default() : test::RandomCamera(rng, 1.8, 3.0);
    const ZBufferStats s = CompareWithZBuffer(model, pose, camera);
    visible += s.visible_samples;
    hidden += s.hidden_samples;
    errors += s.visible_but_occluded + s.hidden_but_free;
    if (first.empty() && !s.first_error.empty()) {
      first = "trial " + std::to_string(trial) + ": " + s.first_error;
    }
  }
  EXPECT_EQ(errors, 0) << first << " (" << visible << " visible, " << hidden
                       << " hidden samples)";
  EXPECT_GT(hidden, 200);
}

// RayHitsSolid on hand-made rays through a cone.
TEST(RayHitsSolid, ConeAndCaps) {
  const PartShape shape = test::TestCylinder();
  // The part along the camera's x axis at depth 1 m: a side view.
  Eigen::Isometry3d camera_from_part = Eigen::Isometry3d::Identity();
  camera_from_part.linear() =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY())
          .toRotationMatrix();
  camera_from_part.translation() = Eigen::Vector3d(-0.15, 0.0, 1.0);
  const PartSolid solid =
      MakePartSolid(QuadricInPart(shape), shape, camera_from_part, 0.01);
  ASSERT_TRUE(solid.present);
  ASSERT_TRUE(solid.fully_in_front);
  // Through the middle: hits before depth 2 m, not before depth 0.9 m.
  EXPECT_TRUE(RayHitsSolid(solid, {0.0, 0.0, 2.0}, 0.0, 1.0));
  EXPECT_FALSE(RayHitsSolid(solid, {0.0, 0.0, 0.9}, 0.0, 1.0));
  // Beside the cylinder (5 cm off, radius 4 cm): no hit.
  EXPECT_FALSE(RayHitsSolid(solid, {0.0, 0.1, 2.0}, 0.0, 1.0));
  // Past the end of the part (x = 0.2 > 0.15): no hit.
  EXPECT_FALSE(RayHitsSolid(solid, {0.4, 0.0, 2.0}, 0.0, 1.0));
  // End on: a cap occludes as a disc.
  Eigen::Isometry3d end_on = Eigen::Isometry3d::Identity();
  end_on.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  const PartSolid cap =
      MakePartSolid(QuadricInPart(shape), shape, end_on, 0.01);
  EXPECT_TRUE(RayHitsSolid(cap, {0.01, 0.01, 2.0}, 0.0, 1.0));
  EXPECT_FALSE(RayHitsSolid(cap, {0.01, 0.01, 0.99}, 0.0, 1.0));
}

TEST(IsOccluded, JointsBehindTheTorso) {
  const Model model;
  ModelProjector projector(model);
  const Camera camera = Camera::Default();
  // Arm swung back behind the body: seen from the front, the hand tip is
  // hidden by the torso; arms down, the hand tip beside the hips is visible.
  const Kinematics back =
      ForwardKinematics(model, MakePose({-50, -15, 0, 0, 0, 0, 0, 0}));
  const Eigen::Vector3d tip = back.arms[0].hand_tip;
  ASSERT_LT(tip.z(), -0.1);
  ASSERT_LT(std::abs(tip.x()), 0.1);
  EXPECT_TRUE(projector.IsOccluded(back, camera, tip, Index(PartId::kRHand)));
  const Kinematics down = ForwardKinematics(model, Pose::Zero());
  const std::array<int, 2> elbow_parts = {Index(PartId::kRUpperArm),
                                          Index(PartId::kRForearm)};
  EXPECT_FALSE(
      projector.IsOccluded(down, camera, down.arms[0].elbow, elbow_parts));
  // The elbow centre is inside the limbs: hidden by them unless skipped.
  EXPECT_TRUE(projector.IsOccluded(down, camera, down.arms[0].elbow, -1));
  // Arms down seen from the person's left, slightly from behind: the right
  // elbow is hidden by the torso, the left one is not.
  const Kinematics& across = down;
  const Camera side =
      Camera::LookAt(640, 480, 525.0, {2.4, 0.0, -0.3}, {0.0, -0.2, 0.0},
                     Eigen::Vector3d::UnitY());
  EXPECT_TRUE(
      projector.IsOccluded(across, side, across.arms[0].elbow, elbow_parts));
  EXPECT_FALSE(projector.IsOccluded(
      across, side, across.arms[1].elbow,
      std::array<int, 2>{Index(PartId::kLUpperArm), Index(PartId::kLForearm)}));
}

}  // namespace
}  // namespace qmocap
