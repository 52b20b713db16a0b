// The colour term of section IV-B: per-channel normalised histograms of N_b
// bins over the projected hand region, compared with the reference histogram
// of initialisation by the Bhattacharyya coefficient
//   rho = sum_j sqrt(h_j h_ref_j),  d = (1 - rho)^(1/2),
//   d_bh = K_bh sum_{c in R,G,B} d(h^c, h_ref^c).
// The hand region of a hypothesis is sampled on a fixed grid of points
// spanning the hand's projected silhouette (grid_along x grid_across), so the
// cost does not depend on the image size. Grid points off the image count as
// a full mismatch (d = 1 per channel) in proportion, so leaving the image does
// not pay.
#ifndef QMOCAP_TRACKER_PF_COLOUR_COST_H_
#define QMOCAP_TRACKER_PF_COLOUR_COST_H_

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <string>

#include "tracker/model/camera.h"
#include "tracker/model/dof.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model.h"

namespace qmocap::pf {

inline constexpr int kMaxColourBins = 64;

struct ColourHistogram {
  int bins = 8;
  std::array<std::array<double, kMaxColourBins>, 3> h{};  // per channel, sum 1
  int count = 0;                                          // pixels that went in
};

struct ColourCostOptions {
  double k_bh = 1.0;  // K_bh
  int grid_along = 6;
  int grid_across = 4;
  // Grid across the hand spans this fraction of its projected width.
  double width_fraction = 0.7;
  void Check(const std::string& source = "tracker config") const;
};

// Histogram of the bin image `bins` (CV_8UC3, see ImageFeatures) over `rect`
// (clipped to the image).
// With `soft`, `bins` holds channel values and each is shared between its two
// nearest bins (SoftBin).
ColourHistogram HistogramOfRect(const cv::Mat& bins, int nbins, cv::Rect rect,
                                bool soft = false);

// The soft binning of channel value v into n bins of width 256 / n: weight
// 1 - *upper to bin *lower and *upper to bin *lower + 1, linear in the
// distance from the bins' centres; values beyond the first or last centre go
// wholly to that bin (*upper = 0).
inline void SoftBin(unsigned v, int n, int* lower, double* upper) {
  const double pos = (v + 0.5) * n / 256.0 - 0.5;
  if (!(pos > 0.0)) {
    *lower = 0;
    *upper = 0.0;
    return;
  }
  const int b = static_cast<int>(pos);
  if (b >= n - 1) {
    *lower = n - 1;
    *upper = 0.0;
    return;
  }
  *lower = b;
  *upper = pos - b;
}

// sqrt(1 - rho) per channel, summed over the three channels (not scaled).
double BhattacharyyaSum(const ColourHistogram& a, const ColourHistogram& b);

// Grid points of the hand of `side` in pixel coordinates, for the pose in
// `kin`; `in_image[i]` tells whether point i falls inside. Returns the number
// of points (grid_along * grid_across). `uv` and `in_image` must hold that
// many.
int HandGrid(const Model& model, const Kinematics& kin, const Camera& camera,
             Side side, const ColourCostOptions& options, Eigen::Vector2d* uv,
             bool* in_image);

// d_bh for one hand (K_bh applied).
double ColourCost(const Model& model, const Kinematics& kin,
                  const Camera& camera, const cv::Mat& bins, int nbins,
                  Side side, const ColourHistogram& reference,
                  const ColourCostOptions& options, bool soft = false);

// The reference rectangle used when the hand's image region is not given (on
// synthetic sequences): a square on the projected centre of the hand, sized to
// stay inside it. Clipped to the image; empty when the hand is not visible.
cv::Rect HandRectFromPose(const Model& model, const Kinematics& kin,
                          const Camera& camera, Side side);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_COLOUR_COST_H_
