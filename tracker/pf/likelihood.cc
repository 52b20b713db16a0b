#include "tracker/pf/likelihood.h"

#include <cmath>

#include "tracker/model/error.h"

namespace qmocap::pf {

void LikelihoodOptions::Check(const std::string& source) const {
  edges.Check(source);
  colour.Check(source);
  prior.Check(source);
  collision.Check(source);
  projection.Check();
  if (!std::isfinite(lambda1) || lambda1 < 0.0) {
    throw InputError(source, "colour.lambda1", "must be finite and >= 0");
  }
  if (!std::isfinite(lambda2) || lambda2 < 0.0) {
    throw InputError(source, "prior.lambda2", "must be finite and >= 0");
  }
  if (!std::isfinite(lambda3) || lambda3 < 0.0) {
    throw InputError(source, "collision.lambda3", "must be finite and >= 0");
  }
}

struct Likelihood::Worker {
  Worker(const Model& model, const ProjectionOptions& options)
      : projector(model, options) {}
  ModelProjector projector;
  Kinematics kin;
  ProjectedModel projection;
};

Likelihood::Likelihood(const Model& model, const Camera& camera,
                       LikelihoodOptions options, int workers)
    : model_(model), camera_(camera), options_(options) {
  options_.Check();
  for (int i = 0; i < std::max(1, workers); ++i) {
    workers_.push_back(std::make_unique<Worker>(model_, options_.projection));
  }
  for (Side s : kSides) {
    bool free = false;
    for (int d = FirstDof(s); d < FirstDof(s) + kDofsPerArm; ++d) {
      free = free || !model_.fixed[d];
    }
    const int a = static_cast<int>(s);
    arm_free_[a] = free;
    for (PartId p : {UpperArm(s), Forearm(s), Hand(s)}) {
      edge_parts_[Index(p)] = free;
      arm_parts_[a][Index(p)] = free;
    }
    // eq. (14) restricted to this arm: the other arm's DOFs count as fixed.
    for (int d = 0; d < kNumDofs; ++d) {
      arm_dof_mask_[a][d] = model_.fixed[d] || d / kDofsPerArm != a;
    }
  }
  edge_parts_[Index(PartId::kTorso)] = options_.edges.static_parts;
  edge_parts_[Index(PartId::kHead)] = options_.edges.static_parts;
  static_parts_[Index(PartId::kTorso)] = options_.edges.static_parts;
  static_parts_[Index(PartId::kHead)] = options_.edges.static_parts;
  for (int p = 0; p < kNumParts; ++p) {
    if (edge_parts_[p]) output_parts_ |= 1u << p;
  }
}

Likelihood::~Likelihood() = default;

void Likelihood::SetFrame(const ImageFeatures* features, const Pose& x_def) {
  features_ = features;
  x_def_ = x_def;
}

void Likelihood::SetReference(Side side, const ColourHistogram& reference) {
  reference_[static_cast<int>(side)] = reference;
}

CostTerms Likelihood::Terms(const Pose& pose, int worker) {
  return Evaluate(pose, worker, true);
}

CostTerms Likelihood::Evaluate(const Pose& pose, int worker, bool detail) {
  Worker& w = *workers_[worker];
  CostTerms t;
  ForwardKinematics(model_, pose, &w.kin);
  // Only the sampled parts need their hidden lines removed, and only the
  // outline's lengths are read.
  w.projection.with_outline = false;
  w.projector.Project(w.kin, camera_, &w.projection, output_parts_);
  if (detail) {
    t.edge_detail =
        EdgeCost(w.projection, *features_, edge_parts_, options_.edges);
  }
  for (Side s : kSides) {
    const int a = static_cast<int>(s);
    if (!arm_free_[a]) continue;
    const double edges =
        EdgeCost(w.projection, *features_, arm_parts_[a], options_.edges).cost;
    double colour = 0.0;
    if (options_.use_colour && options_.lambda1 > 0.0 && reference_[a]) {
      colour = ColourCost(model_, w.kin, camera_, features_->bins,
                          features_->colour_bins, s, *reference_[a],
                          options_.colour, features_->colour_soft);
    }
    double prior = 0.0;
    if (options_.lambda2 > 0.0) {
      prior = StabilisationCost(pose, x_def_, arm_dof_mask_[a],
                                options_.prior.k_s, options_.prior.dof_weight);
    }
    const bool flex_free = !model_.fixed[FirstDof(s)];
    const double extension =
        flex_free ? ExtensionCost(pose, s, options_.prior.extension_k,
                                  extension_allowance_[a])
                  : 0.0;
    t.edges += edges;
    t.colour += colour;
    t.prior += prior;
    t.extension += extension;
    t.arm[a] = edges + options_.lambda1 * colour + options_.lambda2 * prior +
               extension;
  }
  if (options_.edges.static_parts) {
    const double e =
        EdgeCost(w.projection, *features_, static_parts_, options_.edges).cost;
    t.edges += e;
    t.shared += e;
  }
  if (options_.lambda3 > 0.0) {
    t.collision = InCollision(model_, w.kin, options_.collision) ? 1.0 : 0.0;
    t.shared += options_.lambda3 * t.collision;
  }
  t.total = t.shared + t.arm[0] + t.arm[1];
  return t;
}

double Likelihood::Cost(const Pose& pose, int worker) {
  return Evaluate(pose, worker, false).total;
}

void Likelihood::CostParts(const Pose& pose, int worker, double* shared,
                           std::array<double, 2>* arm) {
  const CostTerms t = Evaluate(pose, worker, false);
  *shared = t.shared;
  *arm = t.arm;
}

const ProjectedModel& Likelihood::Project(const Pose& pose) {
  Worker& w = *workers_[0];
  ForwardKinematics(model_, pose, &w.kin);
  w.projection.with_outline = true;
  w.projector.Project(w.kin, camera_, &w.projection);
  return w.projection;
}

}  // namespace qmocap::pf
