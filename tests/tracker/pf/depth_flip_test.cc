#include "tracker/pf/depth_flip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "tracker/model/kinematics.h"
#include "tracker/pf/particle_filter.h"
#include "tracker/pf/thread_pool.h"

namespace qmocap::pf {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A camera 2.5 m in front of the chest, a little above and to the side.
const Eigen::Vector3d kCamera(0.3, 0.2, 2.5);

Pose BentArms() {
  Pose p;
  p << 40 * kDeg, 30 * kDeg, 20 * kDeg, 70 * kDeg,  // right
      25 * kDeg, 50 * kDeg, -30 * kDeg, 45 * kDeg;  // left
  return p;
}

// Unit direction from the camera to a point: its image.
Eigen::Vector3d Ray(const Eigen::Vector3d& p) {
  return (p - kCamera).normalized();
}

TEST(DepthFlip, InverseKinematicsRecoversTheAngles) {
  const Model model;
  for (const Pose& pose :
       {BentArms(), Pose(Pose::Constant(10 * kDeg)),
        Pose((Pose() << 120 * kDeg, 100 * kDeg, -60 * kDeg, 130 * kDeg,
              -30 * kDeg, -20 * kDeg, 80 * kDeg, 5 * kDeg)
                 .finished())}) {
    const Kinematics kin = ForwardKinematics(model, pose);
    for (Side s : kSides) {
      const ArmJoints& j = kin.arms[static_cast<int>(s)];
      const ArmAngles truth = pose.segment<kDofsPerArm>(FirstDof(s));
      const std::optional<ArmAngles> a =
          ArmInverseKinematics(model, s, j.elbow, j.wrist, truth);
      ASSERT_TRUE(a.has_value());
      for (int k = 0; k < kDofsPerArm; ++k) {
        EXPECT_NEAR((*a)[k], truth[k], 1e-9)
            << "side " << static_cast<int>(s) << " dof " << k;
      }
    }
  }
}

TEST(DepthFlip, InverseKinematicsRejectsPosesOutsideTheLimits) {
  const Model model;
  // Elbow behind the shoulder at the arm's full length, wrist bent back
  // beyond the elbow's range: no solution within the limits.
  const Eigen::Vector3d shoulder = model.ShoulderInWorld(Side::kRight);
  const double upper = model.arms[0].upper_arm.length;
  const Eigen::Vector3d elbow = shoulder + Eigen::Vector3d(0, -upper, 0);
  const Eigen::Vector3d wrist =
      elbow + model.arms[0].forearm.length * Eigen::Vector3d(0, 0, -1);
  EXPECT_FALSE(
      ArmInverseKinematics(model, Side::kRight, elbow, wrist, ArmAngles::Zero())
          .has_value());
}

// Poses on a coarse grid over the joint ranges, both arms alike.
std::vector<Pose> GridPoses() {
  std::vector<Pose> poses;
  for (double flex : {-20.0, 30.0, 80.0, 130.0}) {
    for (double abd : {0.0, 40.0, 90.0}) {
      for (double rot : {-60.0, 0.0, 60.0}) {
        for (double elbow : {20.0, 70.0, 120.0}) {
          Pose p;
          p << flex, abd, rot, elbow, flex, abd, rot, elbow;
          poses.push_back(p * kDeg);
        }
      }
    }
  }
  return poses;
}

TEST(DepthFlip, FlipsKeepTheImageAndTheLengthsButChangeTheDepth) {
  const Model model;
  int forearm_flips = 0, upper_arm_flips = 0;
  for (const Pose& pose : GridPoses()) {
    const Kinematics kin = ForwardKinematics(model, pose);
    for (Side s : kSides) {
      const int arm = static_cast<int>(s);
      const ArmJoints& j = kin.arms[arm];
      const ArmFlips flips = DepthFlips(model, pose, s, kCamera);
      for (int f = 0; f < flips.count; ++f) {
        Pose flipped = pose;
        flipped.segment<kDofsPerArm>(FirstDof(s)) = flips.angles[f];
        for (int k = 0; k < kDofsPerArm; ++k) {
          const JointLimit& l = model.limits[FirstDof(s) + k];
          EXPECT_GE(flips.angles[f][k], l.min);
          EXPECT_LE(flips.angles[f][k], l.max);
        }
        const ArmJoints& g = ForwardKinematics(model, flipped).arms[arm];
        // Same viewing rays (same image).
        EXPECT_LT((Ray(g.elbow) - Ray(j.elbow)).norm(), 1e-6);
        EXPECT_LT((Ray(g.wrist) - Ray(j.wrist)).norm(), 1e-6);
        // A different 3D pose (unless the limb lies across the ray's
        // tangent, where the two roots meet).
        if (flips.kind[f] == FlipKind::kForearm) {
          ++forearm_flips;
          EXPECT_LT((g.elbow - j.elbow).norm(), 1e-9);
          // Flipping the forearm back gives the pose itself.
          const ArmFlips back = DepthFlips(model, flipped, s, kCamera);
          ASSERT_GE(back.count, 1);
          ASSERT_EQ(back.kind[0], FlipKind::kForearm);
          const Pose again = [&] {
            Pose p = flipped;
            p.segment<kDofsPerArm>(FirstDof(s)) = back.angles[0];
            return p;
          }();
          EXPECT_LT((ForwardKinematics(model, again).arms[arm].wrist - j.wrist)
                        .norm(),
                    1e-6);
        } else {
          ++upper_arm_flips;
        }
      }
    }
  }
  EXPECT_GT(forearm_flips, 10);
  EXPECT_GT(upper_arm_flips, 10);
}

// A cost whose minima (zero) are the given poses: the nearest counts.
class MinimaCost : public ParticleCost {
 public:
  explicit MinimaCost(std::vector<Pose> minima) : minima_(std::move(minima)) {}
  double Cost(const Pose& pose, int) override {
    double best = std::numeric_limits<double>::infinity();
    for (const Pose& m : minima_)
      best = std::min(best, (pose - m).squaredNorm());
    return best / (0.05 * 0.05);
  }

 private:
  std::vector<Pose> minima_;
};

// The right arm alone free, the bent-arms start pose, and the same pose with
// the right arm replaced by its first depth flip.
struct RightArmFlip {
  Model model;
  Pose start = BentArms();
  Pose flipped;
  RightArmFlip() {
    for (int d = FirstDof(Side::kLeft); d < kNumDofs; ++d) {
      model.fixed[d] = true;
    }
    const ArmFlips flips = DepthFlips(model, start, Side::kRight, kCamera);
    EXPECT_GE(flips.count, 1);
    flipped = start;
    if (flips.count >= 1) flipped.segment<kDofsPerArm>(0) = flips.angles[0];
  }
};

TEST(DepthFlip, FilterWithFlipsReachesTheOtherMode) {
  const RightArmFlip setup;
  const Model& model = setup.model;
  const Pose& start = setup.start;
  const Pose& target = setup.flipped;
  ASSERT_NE(target, start);
  // Far from the start in joint space: local diffusion alone cannot get
  // there in a few frames.
  ASSERT_GT((target - start).norm(), 30 * kDeg);
  MinimaCost cost({target});
  ThreadPool pool(1);
  for (double fraction : {0.0, 0.1}) {
    ParticleFilterOptions o;
    o.particles = 200;
    o.process_noise = ParticleFilterOptions::UniformNoise(1 * kDeg);
    o.flip_fraction = fraction;
    ParticleFilter filter(model, o, &pool);
    filter.SetCameraCentre(kCamera);
    filter.Initialise(start);
    for (int k = 1; k <= 5; ++k) filter.Step(k, &cost);
    const double error = (filter.estimate() - target).norm();
    if (fraction > 0.0) {
      EXPECT_LT(error, 5 * kDeg);
    } else {
      EXPECT_GT(error, 20 * kDeg);
    }
  }
}

// Share of the particles nearer to `b` than to `a`.
double ShareNear(const ParticleFilter& f, const Pose& a, const Pose& b) {
  int n = 0;
  for (const Pose& p : f.particles()) {
    n += (p - b).squaredNorm() < (p - a).squaredNorm() ? 1 : 0;
  }
  return static_cast<double>(n) / f.size();
}

TEST(DepthFlip, WeightCorrectionKeepsAFlipFromWinningOnATie) {
  const RightArmFlip setup;
  const Model& model = setup.model;
  const Pose& start = setup.start;
  const Pose& other = setup.flipped;
  ASSERT_NE(other, start);
  // Two equal minima: the start pose and its right forearm flip.
  MinimaCost cost({start, other});
  ThreadPool pool(2);
  std::array<double, 2> share{};
  for (int run = 0; run < 2; ++run) {
    ParticleFilterOptions o;
    o.particles = 400;
    o.process_noise = ParticleFilterOptions::UniformNoise(1 * kDeg);
    o.flip_fraction = 0.2;
    // Run 0: the flips as often in the prior as in the proposal (no charge);
    // run 1: rare in the prior.
    o.flip_prior = run == 0 ? 0.2 : 0.002;
    ParticleFilter filter(model, o, &pool);
    filter.SetCameraCentre(kCamera);
    filter.Initialise(start);
    for (int k = 1; k <= 20; ++k) filter.Step(k, &cost);
    share[run] = ShareNear(filter, start, other);
  }
  // Without the charge the tie lets the flipped mode take a large share;
  // with it, a flip almost never survives.
  EXPECT_GT(share[0], 0.1);
  EXPECT_LT(share[1], 0.02);
}

TEST(DepthFlip, SameSeedSameResultWhateverTheThreadCount) {
  const Model model;
  std::vector<Pose> runs[3];
  const int threads[3] = {1, 2, 7};
  for (int r = 0; r < 3; ++r) {
    ThreadPool pool(threads[r]);
    ParticleFilterOptions o;
    o.particles = 97;
    o.seed = 5;
    o.flip_fraction = 0.3;
    ParticleFilter f(model, o, &pool);
    f.SetCameraCentre(kCamera);
    f.Initialise(BentArms());
    const ArmFlips flips = DepthFlips(model, BentArms(), Side::kLeft, kCamera);
    ASSERT_GE(flips.count, 1);
    Pose other = BentArms();
    other.segment<kDofsPerArm>(FirstDof(Side::kLeft)) = flips.angles[0];
    MinimaCost cost({BentArms(), other});
    for (int k = 1; k < 10; ++k) {
      f.Step(k, &cost);
      runs[r].push_back(f.estimate());
    }
  }
  for (int r = 1; r < 3; ++r) {
    for (std::size_t k = 0; k < runs[0].size(); ++k) {
      for (int d = 0; d < kNumDofs; ++d) {
        EXPECT_EQ(runs[r][k][d], runs[0][k][d]) << "threads " << threads[r];
      }
    }
  }
}

TEST(DepthFlip, FlipFractionIsChecked) {
  ParticleFilterOptions o;
  o.flip_fraction = 1.0;
  EXPECT_ANY_THROW(o.Check());
  o.flip_fraction = 0.2;
  EXPECT_NO_THROW(o.Check());
  o.flip_prior = 0.0;
  try {
    o.Check();
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("filter.flip_prior"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace qmocap::pf
