// Hand-colour proposals for the local search (beyond-paper).
//
// Motion faster than the process noise can leave an arm's particles so far
// behind that no random search around them reaches the hand again (fast
// gestures, motion blur). The hand's colour is known from the
// initialisation (section IV-B), so the image itself says where the hands
// may be: importance sampling from a colour detector, as in Isard and
// Blake's ICondensation (ECCV 1998).
//
// Each frame:
//   1. Every `step_px`-th pixel gets the ratio of its colour's probability
//      under the hand's reference histogram to that under the histogram of
//      the whole frame (Swain and Ballard's ratio histogram), capped,
//      with the channels taken as independent (the reference holds
//      per-channel histograms);
//   2. the ratio is averaged over a hand-sized window around each pixel;
//      the local maxima of that score above `min_score` are the colour peaks
//      (the head's image, which is skin too, is left out);
//   3. for each arm, the `peaks` best peaks within its reach in the image
//      and farther than `skip_hand_fraction` hand lengths from where the
//      current estimate puts either hand (its own: the filter is there
//      already; the other: two arms on one hand is a classic failure of
//      monocular trackers) each give one pose per start: the
//      arm's joint angles that put the hand's centre on the peak, by
//      Levenberg-Marquardt on the reprojection error with a weak pull
//      towards the start, within the joint limits. Five starts: the
//      estimate's arm turning its forearm about the elbow (a stiff pull on
//      the upper arm) and moving as a whole; the estimate's arm with the
//      elbow nearly straight (forearm turning) and bent (as a whole), for
//      other depths of the hand; the initial pose's arm. Solutions within
//      0.05 rad of each other on every DOF count once. With `swivel_rad` > 0
//      each solution also comes with its elbow swung by +-swivel_rad about
//      the shoulder-hand axis (the hand's position leaves that one DOF free;
//      depth_flip.h's inverse kinematics gives the angles).
// The poses are candidates of the filter's local search (particle_filter.h,
// SetSearchProposals): they are weighed by the whole cost like every other
// candidate and are taken only where they beat the best particle by the
// search's min_gain, so a colour blob in the clutter that does not look like
// an arm changes nothing.
//
// Deterministic; reads only the frame's colour bins, the camera, the model,
// the reference histograms, the initial pose and the last estimate.
#ifndef QMOCAP_TRACKER_PF_HAND_PROPOSALS_H_
#define QMOCAP_TRACKER_PF_HAND_PROPOSALS_H_

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/dof.h"
#include "tracker/model/model.h"
#include "tracker/pf/colour_cost.h"

namespace qmocap::pf {

struct HandProposalOptions {
  bool enabled = true;
  // Colour peaks proposed per arm and frame (each gives one pose per start).
  int peaks = 2;
  // The ratio of step 1 is capped at ratio_cap; a peak's score is the mean
  // capped ratio over its window, at least min_score (in (0, ratio_cap]).
  double ratio_cap = 8.0;
  double min_score = 1.0;
  // Sampling step of the score map, pixels.
  int step_px = 2;
  // Each pose also comes with the elbow swung by -swivel_rad and +swivel_rad
  // about the shoulder-hand axis (the hand stays; 0 = off, the default:
  // docs/tracker.md measures 0.5 and 0.3).
  double swivel_rad = 0.0;
  // Peaks nearer than this many hand lengths (in the image) to a hand of
  // the estimate are not proposed.
  double skip_hand_fraction = 0.5;
  // Throws InputError naming the field.
  void Check(const std::string& source = "tracker config") const;
};

// One colour peak: its pixel and its score.
struct ColourPeak {
  Eigen::Vector2d px;
  double score = 0.0;
};

// The arm's joint angles, from `start`, that put the hand centre's image on
// `target_px`: Levenberg-Marquardt on the reprojection error (pixels) plus a
// pull towards `start` (`pull_rad[j]`: the deviation of DOF j, radians, that
// costs as much as one pixel), within the model's limits; fixed DOFs keep
// their value. Returns nullopt when the hand cannot reach the target within
// `tolerance_px`.
std::optional<Eigen::Vector4d> ArmForHandPixel(
    const Model& model, const Camera& camera, Side side,
    const Eigen::Vector4d& start, const Eigen::Vector2d& target_px,
    const Eigen::Vector4d& pull_rad = Eigen::Vector4d::Constant(2.0),
    double tolerance_px = 2.0);

class HandProposer {
 public:
  HandProposer(const Model& model, const Camera& camera,
               HandProposalOptions options);

  // The hand's reference histogram (a side without one proposes nothing).
  void SetReference(Side side, const ColourHistogram& reference);
  // The initial pose, the last start of the inverse kinematics (an arm lost
  // far from its hand is nearer to where it began than to the estimate).
  void SetInitialPose(const Pose& pose) { initial_ = pose; }

  // The proposals for the frame whose colour bins are `bins` (ImageFeatures:
  // `nbins` per channel, or the channel values with `soft`), from the
  // estimate `from`. Clears `poses` and `sides` and fills them: pose i moves
  // only arm sides[i] (the other arm is `from`'s).
  void Propose(const cv::Mat& bins, int nbins, bool soft, const Pose& from,
               std::vector<Pose>* poses, std::vector<Side>* sides);

  // The last frame's peaks for `side` (those within reach, best first,
  // before the skip near the estimate's hand).
  const std::vector<ColourPeak>& peaks(Side side) const {
    return peaks_[static_cast<int>(side)];
  }
  const HandProposalOptions& options() const { return options_; }

 private:
  // The frame's bins on the step grid (cells_) and their histograms.
  void PrepareCells(const cv::Mat& bins, int nbins, bool soft);
  // score_ for `side` from cells_, the window (2 window_cells + 1) cells
  // wide.
  void ScoreMap(int nbins, Side side, int window_cells);

  Model model_;
  Camera camera_;
  HandProposalOptions options_;
  std::array<std::optional<ColourHistogram>, 2> reference_;
  std::optional<Pose> initial_;
  std::array<std::vector<ColourPeak>, 2> peaks_;
  // Scratch: the frame's bins on the step grid and their histograms; the
  // ratio map, its integral and the windowed score of the arm at hand, its
  // table of ratios by colour; each arm's proposals.
  cv::Mat cells_;
  std::array<std::array<double, kMaxColourBins>, 3> frame_h_{};
  cv::Mat ratio_, integral_, score_;
  std::vector<float> table_;
  std::array<std::vector<Pose>, 2> side_poses_;
};

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_HAND_PROPOSALS_H_
