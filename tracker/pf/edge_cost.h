// The contour term of the measurement model, eqs. (12)-(13): the distance
// transform of the image edges sampled along the visible projected outline.
//
// The sum of eq. (12) is normalised into a length-weighted mean, so a pose is
// not favoured for having a shorter outline, and every pixel of outline that
// is hidden (by another part) or off-image is charged `hidden_cost_px` as if
// it had been sampled there, so a hypothesis cannot lower its cost by hiding
// itself:
//   d_f = K_ch (sum_j d(p_j) l_j + hidden_cost_px L_missing)
//             / (sum_j l_j + L_missing)
// where p_j are points every `sample_step_px` along the visible in-image
// outline, l_j the outline length each stands for, and d the eq. (13)
// combined DT of ImageFeatures::dt (oriented: see EdgeCostOptions).
#ifndef QMOCAP_TRACKER_PF_EDGE_COST_H_
#define QMOCAP_TRACKER_PF_EDGE_COST_H_

#include <array>
#include <string>

#include "tracker/model/dof.h"
#include "tracker/model/projection.h"
#include "tracker/pf/features.h"

namespace qmocap::pf {

struct EdgeCostOptions {
  double sample_step_px = 4.0;  // k of the sampling
  double k_ch = 4.0;            // K_ch of eq. (12), per pixel of mean DT
  double hidden_cost_px = 4.0;  // DT charged per hidden/off-image pixel
  // Include the torso and head, which do not depend on the pose.
  bool static_parts = false;
  // Oriented matching (beyond-paper): a sample whose nearest edge pixel has
  // a gradient more than this many degrees off the outline's normal counts
  // as at least `orientation_mismatch_px` away. 0 disables (plain eq. 12).
  // Keeps the outline from locking onto texture (stripes run across a
  // sleeve) and onto clutter crossing the limb.
  double orientation_tolerance_deg = 30.0;
  double orientation_mismatch_px = 10.0;
  void Check(const std::string& source = "tracker config") const;
};

struct EdgeCostResult {
  double cost = 0.0;        // d_f
  double mean_dt_px = 0.0;  // mean DT over the visible in-image samples
  int samples = 0;
  double visible_px = 0.0;  // visible in-image outline length
  double missing_px = 0.0;  // hidden or off-image outline length
};

// `parts[p]`: whether part p contributes (see EdgeCostOptions::static_parts
// and fixed arms).
EdgeCostResult EdgeCost(const ProjectedModel& projection,
                        const ImageFeatures& features,
                        const std::array<bool, kNumParts>& parts,
                        const EdgeCostOptions& options);

// The direction of the normal of an outline piece with direction `d` (not
// zero), in whole degrees [0, 180): the nearest integer to
// atan2(d.x, -d.y) in degrees, taken modulo 180. Computed with a polynomial
// arctangent, and with std::atan2 where the angle lies within 0.002 deg of a
// rounding boundary, so the result equals that of the std::atan2 formula
// exactly (OutlineNormalDegreesReference).
int OutlineNormalDegrees(const Eigen::Vector2d& d);
int OutlineNormalDegreesReference(const Eigen::Vector2d& d);

// Clips segment a-b to the image rectangle [0, w-1] x [0, h-1] (pixel
// centres); false when nothing is left.
bool ClipToImage(Eigen::Vector2d* a, Eigen::Vector2d* b, int width, int height);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_EDGE_COST_H_
