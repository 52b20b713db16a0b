// Tests of the hand-colour proposals (hand_proposals.h).
#include "tracker/pf/hand_proposals.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "tests/tracker/pf/test_scene.h"
#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"
#include "tracker/pf/colour_cost.h"
#include "tracker/pf/features.h"

namespace qmocap::pf {
namespace {

TEST(ArmForHandPixel, PutsTheHandOnTheTarget) {
  const Model model;
  const Camera camera = Camera::Default(640, 480);
  for (int k = 0; k < 60; k += 7) {
    const Pose truth = testing::TestMotion(k);
    const Pose start = testing::TestMotion(k + 20);
    for (Side s : kSides) {
      const int d = FirstDof(s);
      const auto target =
          camera.Project(HandCentre(model, s, truth.segment<4>(d)));
      ASSERT_TRUE(target);
      const auto x =
          ArmForHandPixel(model, camera, s, start.segment<4>(d), *target);
      ASSERT_TRUE(x) << "frame " << k;
      const auto uv = camera.Project(HandCentre(model, s, *x));
      EXPECT_LT((*uv - *target).norm(), 2.0);
      for (int j = 0; j < 4; ++j) {
        EXPECT_GE((*x)[j], model.limits[d + j].min);
        EXPECT_LE((*x)[j], model.limits[d + j].max);
      }
    }
  }
}

TEST(ArmForHandPixel, KeepsFixedDofsAndGivesUpOutOfReach) {
  Model model;
  model.fixed[FirstDof(Side::kRight) + 2] = true;  // rotation
  const Camera camera = Camera::Default(640, 480);
  const Pose truth = testing::TestMotion(3);
  Pose start = testing::TestMotion(25);
  start[2] = truth[2];
  const auto target =
      camera.Project(HandCentre(model, Side::kRight, truth.head<4>()));
  const auto x =
      ArmForHandPixel(model, camera, Side::kRight, start.head<4>(), *target);
  ASSERT_TRUE(x);
  EXPECT_EQ((*x)[2], start[2]);
  // A pixel on the far side of the image, beyond the right arm's reach.
  EXPECT_FALSE(ArmForHandPixel(model, camera, Side::kRight, start.head<4>(),
                               Eigen::Vector2d(639.0, 0.0)));
}

struct Scene {
  Model model;
  Camera camera = Camera::Default(640, 480);
  cv::Mat bins;
  std::array<ColourHistogram, 2> reference;
  FeatureOptions features;
};

// The test scene at `pose` over clutter, its colour bins and the hands'
// references taken where `pose` puts them.
Scene MakeScene(const Pose& pose, int colour_bins = 4, bool soft = false) {
  Scene s;
  s.features.colour_bins = colour_bins;
  s.features.colour_soft = soft;
  const cv::Mat frame = testing::RenderScene(
      s.model, s.camera, pose,
      testing::Background(s.camera.width, s.camera.height, true, 7));
  FeatureExtractor fx(s.features);
  ImageFeatures f;
  fx.Compute(frame, &f, nullptr);
  s.bins = f.bins.clone();
  const Kinematics kin = ForwardKinematics(s.model, pose);
  for (Side side : kSides) {
    s.reference[static_cast<int>(side)] = HistogramOfRect(
        f.bins, f.colour_bins, HandRectFromPose(s.model, kin, s.camera, side),
        f.colour_soft);
  }
  return s;
}

// (colour bins, soft binning): 4 bins (the default, a table of colours), 32
// (one product per cell), and 4 soft bins (the bins image holds the channel
// values).
class HandProposerBins : public ::testing::TestWithParam<std::pair<int, bool>> {
};

INSTANTIATE_TEST_SUITE_P(Bins, HandProposerBins,
                         ::testing::Values(std::pair(4, false),
                                           std::pair(32, false),
                                           std::pair(4, true)));

TEST_P(HandProposerBins, FindsTheHandsAndProposesPosesThatReachThem) {
  const Pose truth = testing::TestMotion(10);
  const auto [bins, soft] = GetParam();
  const Scene scene = MakeScene(truth, bins, soft);
  HandProposer proposer(scene.model, scene.camera, {});
  for (Side s : kSides) {
    proposer.SetReference(s, scene.reference[static_cast<int>(s)]);
  }
  // The estimate lags far behind: both arms 0.5 rad off on every DOF.
  Pose from = truth;
  from.array() -= 0.5;
  from = scene.model.Clamp(from);
  std::vector<Pose> poses;
  std::vector<Side> sides;
  proposer.Propose(scene.bins, scene.features.colour_bins, soft, from, &poses,
                   &sides);
  ASSERT_EQ(poses.size(), sides.size());
  for (Side s : kSides) {
    const int d = FirstDof(s);
    const Eigen::Vector2d hand =
        *scene.camera.Project(HandCentre(scene.model, s, truth.segment<4>(d)));
    // The hand's length in the image: the peaks find the hand, not its
    // centre to the pixel (the reference is a square in its middle).
    const Kinematics kin = ForwardKinematics(scene.model, truth);
    const double hand_px =
        (*scene.camera.Project(kin.arms[static_cast<int>(s)].hand_tip) -
         *scene.camera.Project(kin.arms[static_cast<int>(s)].wrist))
            .norm();
    ASSERT_GT(hand_px, 20.0);
    // A peak on the hand.
    const std::vector<ColourPeak>& peaks = proposer.peaks(s);
    ASSERT_FALSE(peaks.empty());
    double nearest_peak = 1e9;
    for (const ColourPeak& p : peaks) {
      nearest_peak = std::min(nearest_peak, (p.px - hand).norm());
    }
    EXPECT_LT(nearest_peak, 0.5 * hand_px);
    // A proposal whose hand is there, moving only this arm.
    double nearest_pose = 1e9;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (sides[i] != s) continue;
      const int other =
          FirstDof(s == Side::kRight ? Side::kLeft : Side::kRight);
      EXPECT_EQ(poses[i].segment<4>(other), from.segment<4>(other));
      const Eigen::Vector2d uv = *scene.camera.Project(
          HandCentre(scene.model, s, poses[i].segment<4>(d)));
      nearest_pose = std::min(nearest_pose, (uv - hand).norm());
    }
    EXPECT_LT(nearest_pose, 0.5 * hand_px + 2.0);
  }
}

TEST(HandProposer, ProposesNothingWhereTheEstimateAlreadyIs) {
  const Pose truth = testing::TestMotion(10);
  const Scene scene = MakeScene(truth);
  HandProposalOptions o;
  o.peaks = 1;
  HandProposer proposer(scene.model, scene.camera, o);
  for (Side s : kSides) {
    proposer.SetReference(s, scene.reference[static_cast<int>(s)]);
  }
  std::vector<Pose> poses;
  std::vector<Side> sides;
  proposer.Propose(scene.bins, scene.features.colour_bins, false, truth, &poses,
                   &sides);
  // Each arm's best peak is its own hand, where the estimate already is.
  for (Side s : kSides) {
    const int d = FirstDof(s);
    const Eigen::Vector2d hand =
        *scene.camera.Project(HandCentre(scene.model, s, truth.segment<4>(d)));
    ASSERT_FALSE(proposer.peaks(s).empty());
    EXPECT_LT((proposer.peaks(s)[0].px - hand).norm(), 6.0);
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const int d = FirstDof(sides[i]);
    const Eigen::Vector2d uv = *scene.camera.Project(
        HandCentre(scene.model, sides[i], poses[i].segment<4>(d)));
    const Eigen::Vector2d hand = *scene.camera.Project(
        HandCentre(scene.model, sides[i], truth.segment<4>(d)));
    EXPECT_GT((uv - hand).norm(), 6.0);
  }
  // Without references, disabled, or with fixed arms: nothing.
  HandProposer bare(scene.model, scene.camera, o);
  bare.Propose(scene.bins, scene.features.colour_bins, false, truth, &poses,
               &sides);
  EXPECT_TRUE(poses.empty());
  Model fixed = scene.model;
  fixed.fixed.fill(true);
  HandProposer still(fixed, scene.camera, o);
  o.enabled = false;
  HandProposer off(scene.model, scene.camera, o);
  for (Side s : kSides) {
    still.SetReference(s, scene.reference[static_cast<int>(s)]);
    off.SetReference(s, scene.reference[static_cast<int>(s)]);
  }
  Pose away = truth;
  away.array() -= 0.5;
  still.Propose(scene.bins, scene.features.colour_bins, false, away, &poses,
                &sides);
  EXPECT_TRUE(poses.empty());
  off.Propose(scene.bins, scene.features.colour_bins, false, away, &poses,
              &sides);
  EXPECT_TRUE(poses.empty());
  EXPECT_TRUE(sides.empty());
}

// Every pose puts the hand on one of the peaks, the swung ones included
// (they turn the elbow about the shoulder-hand axis); without the swing
// there are fewer.
TEST(HandProposer, SwungPosesKeepTheHandOnItsPeak) {
  const Pose truth = testing::TestMotion(10);
  const Scene scene = MakeScene(truth);
  Pose from = truth;
  from.array() -= 0.5;
  from = scene.model.Clamp(from);
  std::array<std::size_t, 2> count{};
  for (const double swivel : {0.0, 0.5}) {
    HandProposalOptions o;
    o.swivel_rad = swivel;
    HandProposer proposer(scene.model, scene.camera, o);
    for (Side s : kSides) {
      proposer.SetReference(s, scene.reference[static_cast<int>(s)]);
    }
    std::vector<Pose> poses;
    std::vector<Side> sides;
    proposer.Propose(scene.bins, scene.features.colour_bins, false, from,
                     &poses, &sides);
    count[swivel > 0.0 ? 1 : 0] = poses.size();
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Side s = sides[i];
      const Eigen::Vector2d uv = *scene.camera.Project(
          HandCentre(scene.model, s, poses[i].segment<4>(FirstDof(s))));
      double nearest = 1e9;
      for (const ColourPeak& p : proposer.peaks(s)) {
        nearest = std::min(nearest, (p.px - uv).norm());
      }
      EXPECT_LT(nearest, 2.5) << "pose " << i;
    }
  }
  EXPECT_GT(count[0], 0u);
  EXPECT_GT(count[1], count[0]);
}

TEST(HandProposalOptions, CheckNamesTheField) {
  const auto rejected = [](HandProposalOptions o, const std::string& field) {
    try {
      o.Check("t.yaml");
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_EQ(e.file(), "t.yaml");
    }
  };
  HandProposalOptions o;
  o.peaks = -1;
  rejected(o, "filter.search.hand_proposals.peaks");
  o = {};
  o.min_score = 0.0;
  rejected(o, "filter.search.hand_proposals.min_score");
  o = {};
  o.min_score = std::nan("");
  rejected(o, "filter.search.hand_proposals.min_score");
  o = {};
  o.step_px = 0;
  rejected(o, "filter.search.hand_proposals.step_px");
  o = {};
  o.swivel_rad = -0.1;
  rejected(o, "filter.search.hand_proposals.swivel_rad");
  o = {};
  o.skip_hand_fraction = -1.0;
  rejected(o, "filter.search.hand_proposals.skip_hand_fraction");
  EXPECT_NO_THROW(HandProposalOptions{}.Check());
}

}  // namespace
}  // namespace qmocap::pf
