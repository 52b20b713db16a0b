// The combined measurement model of eq. (16), in the log domain:
//   cost(x) = d_f(x) + lambda1 d_bh(x) + lambda2 f_s(x) + lambda3 f_c(x)
// and w = exp(-cost). Per pose: forward kinematics, the analytic projection
// with hidden lines (section III), the contour term (eqs. 12-13, edge_cost.h),
// the hand colour term (IV-B, colour_cost.h), stabilisation (eq. 14) and
// collision (eq. 15, priors.h).
//
// One instance serves all workers: each worker has its own projector and
// scratch, so Cost() does no heap allocation after the first call per worker.
#ifndef QMOCAP_TRACKER_PF_LIKELIHOOD_H_
#define QMOCAP_TRACKER_PF_LIKELIHOOD_H_

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/kinematics.h"
#include "tracker/model/model.h"
#include "tracker/model/projection.h"
#include "tracker/pf/colour_cost.h"
#include "tracker/pf/edge_cost.h"
#include "tracker/pf/features.h"
#include "tracker/pf/particle_filter.h"
#include "tracker/pf/priors.h"

namespace qmocap::pf {

struct LikelihoodOptions {
  EdgeCostOptions edges;
  ColourCostOptions colour;
  StabilisationOptions prior;
  CollisionOptions collision;
  ProjectionOptions projection;
  bool use_colour = true;
  double lambda1 = 1.0;  // colour weight
  // Stabilisation weight: on by default, on the shoulder rotations towards
  // the initial pose (StabilisationOptions); the paper's experiments left it
  // out.
  double lambda2 = 1.0;
  double lambda3 = 5.0;  // collision weight
  void Check(const std::string& source = "tracker config") const;
};

struct CostTerms {
  // d_f: the contour term of each tracked arm (eq. 12-13, each normalised
  // over its own outline; edge_cost.h), summed, plus the torso and head
  // with edges.static_parts.
  double edges = 0.0;
  double colour = 0.0;     // d_bh (K_bh applied, summed over tracked hands)
  double prior = 0.0;      // f_s
  double collision = 0.0;  // f_c, 0 or 1
  double extension = 0.0;  // beyond-paper extension prior (priors.h)
  double total = 0.0;      // eq. (16) exponent
  // Per arm (indexed by Side), weighted as in `total`: the terms that depend
  // on that arm only. shared = total - arm[0] - arm[1].
  std::array<double, 2> arm{};
  double shared = 0.0;
  EdgeCostResult edge_detail;  // over every sampled part together
};

class Likelihood : public ParticleCost {
 public:
  Likelihood(const Model& model, const Camera& camera,
             LikelihoodOptions options, int workers);
  ~Likelihood() override;

  // Preconditions for Cost(): features of the current frame (kept by
  // pointer, must outlive the frame), the prior's x_def.
  void SetFrame(const ImageFeatures* features, const Pose& x_def);
  // Reference histograms for the hands; a side without one has no colour
  // term.
  void SetReference(Side side, const ColourHistogram& reference);
  // Where the extension prior of `side` starts (radians behind the coronal
  // plane, >= 0; ExtensionCost).
  void SetExtensionAllowance(Side side, double allowance) {
    extension_allowance_[static_cast<int>(side)] = allowance;
  }
  bool HasReference(Side side) const {
    return reference_[static_cast<int>(side)].has_value();
  }

  double Cost(const Pose& pose, int worker) override;
  void CostParts(const Pose& pose, int worker, double* shared,
                 std::array<double, 2>* arm) override;
  CostTerms Terms(const Pose& pose, int worker);

  // Which parts the contour term samples (free arms; plus torso and head
  // with edges.static_parts).
  const std::array<bool, kNumParts>& edge_parts() const { return edge_parts_; }
  // The projection of `pose` by worker 0's projector (for overlays).
  const ProjectedModel& Project(const Pose& pose);

  const LikelihoodOptions& options() const { return options_; }

 private:
  struct Worker;
  // `detail`: also fill CostTerms::edge_detail (one more edge pass).
  CostTerms Evaluate(const Pose& pose, int worker, bool detail);

  Model model_;
  Camera camera_;
  LikelihoodOptions options_;
  std::vector<std::unique_ptr<Worker>> workers_;
  const ImageFeatures* features_ = nullptr;
  Pose x_def_ = Pose::Zero();
  std::array<std::optional<ColourHistogram>, 2> reference_;
  std::array<bool, kNumParts> edge_parts_{};
  // edge_parts_ as a bit mask: the parts whose visibility is computed.
  unsigned output_parts_ = 0;
  std::array<std::array<bool, kNumParts>, 2> arm_parts_{};
  std::array<bool, kNumParts> static_parts_{};
  std::array<bool, kNumDofs> arm_dof_mask_[2];
  std::array<bool, 2> arm_free_{};
  std::array<double, 2> extension_allowance_{};
};

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_LIKELIHOOD_H_
