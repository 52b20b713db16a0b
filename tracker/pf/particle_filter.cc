#include "tracker/pf/particle_filter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "tracker/model/error.h"
#include "tracker/pf/depth_flip.h"
#include "tracker/pf/rng.h"

namespace qmocap::pf {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now() - t0)
      .count();
}

// Stream ids that are not particle indices.
constexpr std::uint64_t kResampleStream = 0xffffffffULL;
// Layer ids of the search's streams (beyond any annealing layer).
constexpr std::uint64_t kSearchLayer = 1000;

// Particles per chunk of the weighting: about 0.1 ms of work, so that the
// workers end within that of each other.
constexpr int kEvaluateGrain = 8;

void Require(bool ok, const std::string& source, const std::string& field,
             const std::string& message) {
  if (!ok) throw InputError(source, field, message);
}

}  // namespace

std::array<double, kNumDofs> ParticleFilterOptions::UniformNoise(double sigma) {
  std::array<double, kNumDofs> a;
  a.fill(sigma);
  return a;
}

void ParticleFilterOptions::Check(const std::string& source) const {
  Require(particles > 0, source, "particles",
          "must be > 0, got " + std::to_string(particles));
  Require(std::isfinite(ess_threshold) && ess_threshold >= 0.0 &&
              ess_threshold <= 1.0,
          source, "filter.ess_threshold", "must be in [0, 1]");
  Require(std::isfinite(ar_damping) && ar_damping >= 0.0 && ar_damping <= 1.0,
          source, "filter.ar_damping", "must be in [0, 1]");
  for (int i = 0; i < kNumDofs; ++i) {
    Require(std::isfinite(process_noise[i]) && process_noise[i] >= 0.0, source,
            "filter.process_noise_deg." + std::string(kDofNames[i]),
            "must be finite and >= 0");
  }
  Require(smoothing_lag >= 0 && smoothing_lag <= kMaxSmoothingLag, source,
          "filter.smoothing_lag",
          "must be in [0, " + std::to_string(kMaxSmoothingLag) + "], got " +
              std::to_string(smoothing_lag));
  Require(std::isfinite(estimate_fraction) && estimate_fraction >= 0.0 &&
              estimate_fraction <= 1.0,
          source, "filter.estimate_fraction", "must be in [0, 1]");
  Require(std::isfinite(estimate_noise_scale) && estimate_noise_scale >= 0.0,
          source, "filter.estimate_noise_scale", "must be finite and >= 0");
  Require(std::isfinite(wide_fraction) && wide_fraction >= 0.0 &&
              wide_fraction <= 1.0,
          source, "filter.wide_fraction", "must be in [0, 1]");
  Require(std::isfinite(flip_fraction) && flip_fraction >= 0.0 &&
              flip_fraction < 1.0,
          source, "filter.flip_fraction", "must be in [0, 1)");
  Require(std::isfinite(flip_prior) && flip_prior > 0.0 && flip_prior < 1.0,
          source, "filter.flip_prior", "must be in (0, 1)");
  Require(std::isfinite(wide_noise_scale) && wide_noise_scale >= 0.0, source,
          "filter.wide_noise_scale", "must be finite and >= 0");
  Require(search_rounds >= 0 && search_rounds <= 20, source,
          "filter.search.rounds",
          "must be in [0, 20], got " + std::to_string(search_rounds));
  Require(search_candidates >= 1 && search_candidates <= 4096, source,
          "filter.search.candidates",
          "must be in [1, 4096], got " + std::to_string(search_candidates));
  Require(std::isfinite(search_scale) && search_scale > 0.0, source,
          "filter.search.scale", "must be finite and > 0");
  Require(std::isfinite(search_min_gain) && search_min_gain >= 0.0, source,
          "filter.search.min_gain", "must be finite and >= 0");
  Require(
      std::isfinite(search_share) && search_share > 0.0 && search_share <= 0.5,
      source, "filter.search.share", "must be in (0, 0.5]");
  Require(layers >= 1 && layers <= 20, source, "filter.layers",
          "must be in [1, 20], got " + std::to_string(layers));
  Require(std::isfinite(anneal_rate) && anneal_rate > 0.0 && anneal_rate <= 1.0,
          source, "filter.anneal_rate", "must be in (0, 1]");
  Require(
      std::isfinite(anneal_noise) && anneal_noise > 0.0 && anneal_noise <= 1.0,
      source, "filter.anneal_noise", "must be in (0, 1]");
}

void SystematicResample(const std::vector<double>& w, double u0, int n,
                        std::vector<int>* ancestors) {
  ancestors->resize(n);
  const int m = static_cast<int>(w.size());
  double cumulative = w.empty() ? 0.0 : w[0];
  int j = 0;
  for (int i = 0; i < n; ++i) {
    const double u = (u0 + i) / n;
    while (u > cumulative && j + 1 < m) cumulative += w[++j];
    (*ancestors)[i] = j;
  }
}

double CircularMean(const std::vector<double>& angles,
                    const std::vector<double>& w) {
  double s = 0.0, c = 0.0;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    s += w[i] * std::sin(angles[i]);
    c += w[i] * std::cos(angles[i]);
  }
  return std::atan2(s, c);
}

ParticleFilter::ParticleFilter(const Model& model,
                               ParticleFilterOptions options, ThreadPool* pool)
    : model_(model), options_(options), pool_(pool) {
  options_.Check();
  const int n = options_.particles;
  x_.assign(n, Pose::Zero());
  x_prev_.assign(n, Pose::Zero());
  scratch_x_.assign(n, Pose::Zero());
  scratch_prev_.assign(n, Pose::Zero());
  cost_.assign(n, 0.0);
  log_w_.assign(n, -std::log(static_cast<double>(n)));
  w_.assign(n, 1.0 / n);
  shared_cost_.assign(n, 0.0);
  for (int s = 0; s < 2; ++s) {
    arm_cost_[s].assign(n, 0.0);
    arm_log_w_[s].assign(n, 0.0);
    arm_w_[s].assign(n, 1.0 / n);
    proposal_cost_[s].assign(n, 0.0);
  }
  ancestors_.reserve(n);
  history_.assign(static_cast<std::size_t>(n) * options_.smoothing_lag,
                  Pose::Zero());
  scratch_history_ = history_;
  for (Side s : kSides) {
    bool free = true;
    for (int d = FirstDof(s); d < FirstDof(s) + kDofsPerArm; ++d) {
      free = free && !model_.fixed[d];
    }
    arm_free_[static_cast<int>(s)] = free;
  }
}

void ParticleFilter::SetSearchProposals(std::vector<Pose> poses,
                                        std::vector<Side> sides) {
  if (poses.size() != sides.size()) {
    throw std::invalid_argument("SetSearchProposals: one side per pose");
  }
  proposals_ = std::move(poses);
  proposal_sides_ = std::move(sides);
  SetSearchProposalsFrom(&proposals_, &proposal_sides_);
}

void ParticleFilter::DropProposals() {
  proposals_.clear();
  proposal_sides_.clear();
  proposal_poses_from_ = nullptr;
  proposal_sides_from_ = nullptr;
}

void ParticleFilter::SetSearchProposalsFrom(const std::vector<Pose>* poses,
                                            const std::vector<Side>* sides) {
  if ((poses == nullptr) != (sides == nullptr)) {
    throw std::invalid_argument("SetSearchProposalsFrom: poses and sides");
  }
  proposal_poses_from_ = poses;
  proposal_sides_from_ = sides;
}

void ParticleFilter::Initialise(const Pose& pose) {
  initial_ = model_.Clamp(pose);
  estimate_ = initial_;
  const int n = options_.particles;
  std::fill(x_.begin(), x_.end(), initial_);
  std::fill(x_prev_.begin(), x_prev_.end(), initial_);
  std::fill(history_.begin(), history_.end(), initial_);
  std::fill(log_w_.begin(), log_w_.end(), -std::log(static_cast<double>(n)));
  std::fill(w_.begin(), w_.end(), 1.0 / n);
  lagged_w_ = w_;
  lagged_arm_w_ = arm_w_;
  lagged_from_scratch_ = false;
}

Pose ParticleFilter::Reflect(Pose p) const {
  for (int d = 0; d < kNumDofs; ++d) {
    if (model_.fixed[d]) {
      p[d] = initial_[d];
      continue;
    }
    const double lo = model_.limits[d].min, hi = model_.limits[d].max;
    if (p[d] > hi) p[d] = 2.0 * hi - p[d];
    if (p[d] < lo) p[d] = 2.0 * lo - p[d];
    p[d] = std::clamp(p[d], lo, hi);
  }
  return p;
}

void ParticleFilter::Predict(int frame, bool measure) {
  const double a = options_.ar_damping;
  const double fraction = options_.estimate_fraction;
  // Flips only where a measurement follows to correct them.
  const bool flips =
      measure && options_.flip_fraction > 0.0 && camera_in_world_;
  const double flip_cost =
      flips ? std::log(options_.flip_fraction / options_.flip_prior) : 0.0;
  const double stay_cost = flips ? std::log((1.0 - options_.flip_fraction) /
                                            (1.0 - options_.flip_prior))
                                 : 0.0;
  const int lag = options_.smoothing_lag;
  pool_->ParallelFor(options_.particles, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      Stream rng(StreamKey(options_.seed, static_cast<std::uint64_t>(frame), 0,
                           static_cast<std::uint64_t>(i)));
      if (lag > 0) {
        // The particle's current state becomes its ancestor one frame back.
        Pose* h = &history_[static_cast<std::size_t>(i) * lag];
        std::copy_backward(h, h + lag - 1, h + lag);
        h[0] = x_[i];
      }
      Pose next;
      const bool from_estimate = fraction > 0.0 && rng.Uniform() < fraction;
      if (from_estimate) {
        for (int d = 0; d < kNumDofs; ++d) {
          next[d] = estimate_[d] + options_.estimate_noise_scale *
                                       options_.process_noise[d] * rng.Normal();
        }
        x_prev_[i] = estimate_;
        proposal_cost_[0][i] = proposal_cost_[1][i] = 0.0;
      } else {
        // A share of the particles draws with wider noise: the process
        // noise is a two-component mixture, heavy-tailed for fast moves.
        const double scale = options_.wide_fraction > 0.0 &&
                                     rng.Uniform() < options_.wide_fraction
                                 ? options_.wide_noise_scale
                                 : 1.0;
        Pose current = x_[i], previous = x_prev_[i];
        if (flips) {
          for (Side s : kSides) {
            const int arm = static_cast<int>(s);
            proposal_cost_[arm][i] = 0.0;
            if (!arm_free_[arm]) continue;
            proposal_cost_[arm][i] = stay_cost;
            if (!(rng.Uniform() < options_.flip_fraction)) continue;
            const ArmFlips f =
                DepthFlips(model_, current, s, *camera_in_world_);
            if (f.count == 0) continue;
            const int k = std::min(f.count - 1,
                                   static_cast<int>(rng.Uniform() * f.count));
            current.segment<kDofsPerArm>(FirstDof(s)) = f.angles[k];
            previous.segment<kDofsPerArm>(FirstDof(s)) = f.angles[k];
            proposal_cost_[arm][i] = flip_cost;
          }
        }
        for (int d = 0; d < kNumDofs; ++d) {
          next[d] = current[d] + a * (current[d] - previous[d]) +
                    scale * options_.process_noise[d] * rng.Normal();
        }
        x_prev_[i] = current;
      }
      x_[i] = Reflect(next);
    }
  });
}

void ParticleFilter::Diffuse(int frame, int layer) {
  const double scale = std::pow(options_.anneal_noise, layer);
  pool_->ParallelFor(options_.particles, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      Stream rng(StreamKey(options_.seed, static_cast<std::uint64_t>(frame),
                           static_cast<std::uint64_t>(layer),
                           static_cast<std::uint64_t>(i)));
      Pose next = x_[i];
      for (int d = 0; d < kNumDofs; ++d) {
        next[d] += scale * options_.process_noise[d] * rng.Normal();
      }
      x_[i] = Reflect(next);
    }
  });
}

void ParticleFilter::EvaluateParticle(ParticleCost* cost, int i, int worker) {
  if (options_.partitioned) {
    std::array<double, 2> arm;
    cost->CostParts(x_[i], worker, &shared_cost_[i], &arm);
    arm_cost_[0][i] = arm[0] + proposal_cost_[0][i];
    arm_cost_[1][i] = arm[1] + proposal_cost_[1][i];
    cost_[i] = shared_cost_[i] + arm_cost_[0][i] + arm_cost_[1][i];
  } else {
    cost_[i] =
        cost->Cost(x_[i], worker) + proposal_cost_[0][i] + proposal_cost_[1][i];
  }
}

void ParticleFilter::Evaluate(ParticleCost* cost,
                              const std::function<void()>* alongside) {
  // Chunks claimed as workers become free: a particle's cost varies with its
  // pose, and a worker may start late (`alongside`). A cost depends only on
  // the particle, so the split does not change the result.
  pool_->ParallelForDynamic(
      options_.particles, kEvaluateGrain,
      [&](int begin, int end, int worker) {
        for (int i = begin; i < end; ++i) EvaluateParticle(cost, i, worker);
      },
      alongside);
}

double ParticleFilter::GroupScore(int group, int i) const {
  const double c =
      options_.partitioned ? arm_cost_[group][i] + shared_cost_[i] : cost_[i];
  return std::isnan(c) ? std::numeric_limits<double>::infinity() : c;
}

std::array<double, 2> ParticleFilter::Search(ParticleCost* cost, int frame) {
  const int n = options_.particles;
  // Partitioned, each arm is searched by its own terms (plus the shared
  // ones); otherwise the whole pose by the whole cost, as group 0.
  const int groups = options_.partitioned ? 2 : 1;
  const int group_dofs = options_.partitioned ? kDofsPerArm : kNumDofs;
  const auto dofs = [&](Pose& p, int g) {
    return p.segment(g * group_dofs, group_dofs);
  };
  // Each group's best particle: the lowest score, the first on ties.
  std::array<int, 2> best_index{};
  std::array<double, 2> start_score{}, best_score{};
  Pose base = x_[0];
  for (int g = 0; g < groups; ++g) {
    int best = 0;
    for (int i = 1; i < n; ++i) {
      if (GroupScore(g, i) < GroupScore(g, best)) best = i;
    }
    best_index[g] = best;
    start_score[g] = best_score[g] = GroupScore(g, best);
    dofs(base, g) = dofs(x_[best], g);
  }
  const int candidates = options_.search_candidates;
  // Both pointers are set or neither (SetSearchProposalsFrom).
  const std::vector<Pose>* proposal_poses = proposal_poses_from_;
  const std::vector<Side>* proposal_sides = proposal_sides_from_;
  if (proposal_poses != nullptr &&
      proposal_poses->size() != proposal_sides->size()) {
    throw std::invalid_argument("search proposals: one side per pose");
  }
  const int proposals =
      proposal_poses != nullptr ? static_cast<int>(proposal_poses->size()) : 0;
  search_pose_.resize(std::max(candidates, proposals));
  search_shared_.resize(search_pose_.size());
  search_arm_.resize(search_pose_.size());
  // Moves each group of `base` to the candidate among search_pose_[0,
  // count) (only those of its side, with `sides`) that lowers its score
  // below best_score the most; says whether any group moved.
  const auto take_best = [&](int count, const std::vector<Side>* sides) {
    bool moved = false;
    Pose next = base;
    for (int g = 0; g < groups; ++g) {
      int pick = -1;
      for (int c = 0; c < count; ++c) {
        if (sides != nullptr && static_cast<int>((*sides)[c]) != g) continue;
        const double score =
            search_shared_[c] + (options_.partitioned
                                     ? search_arm_[c][g]
                                     : search_arm_[c][0] + search_arm_[c][1]);
        if (std::isnan(score)) continue;
        if (score < best_score[g]) {
          best_score[g] = score;
          pick = c;
        }
      }
      if (pick >= 0) {
        dofs(next, g) = dofs(search_pose_[pick], g);
        moved = true;
      }
    }
    base = next;
    return moved;
  };
  // The proposals first, each on the arm it moves (the other arm at the
  // best particle's).
  if (proposals > 0) {
    for (int c = 0; c < proposals; ++c) {
      const Pose& proposal = (*proposal_poses)[c];
      Pose p = options_.partitioned ? base : proposal;
      if (options_.partitioned) {
        const int g = static_cast<int>((*proposal_sides)[c]);
        dofs(p, g) = proposal.segment(g * group_dofs, group_dofs);
      }
      search_pose_[c] = Reflect(p);
    }
    pool_->ParallelForDynamic(
        proposals, 1,
        [&](int begin, int end, int worker) {
          for (int c = begin; c < end; ++c) {
            cost->CostParts(search_pose_[c], worker, &search_shared_[c],
                            &search_arm_[c]);
          }
        },
        nullptr);
    take_best(proposals, options_.partitioned ? proposal_sides : nullptr);
  }
  DropProposals();
  double scale = options_.search_scale;
  for (int round = 0; round < options_.search_rounds; ++round) {
    // Candidates around the current best of every group at once.
    pool_->ParallelForDynamic(
        candidates, 1,
        [&](int begin, int end, int worker) {
          for (int c = begin; c < end; ++c) {
            Stream rng(
                StreamKey(options_.seed, static_cast<std::uint64_t>(frame),
                          kSearchLayer + round, static_cast<std::uint64_t>(c)));
            Pose p = base;
            for (int d = 0; d < kNumDofs; ++d) {
              p[d] += scale * options_.process_noise[d] * rng.Normal();
            }
            search_pose_[c] = Reflect(p);
            cost->CostParts(search_pose_[c], worker, &search_shared_[c],
                            &search_arm_[c]);
          }
        },
        nullptr);
    if (!take_best(candidates, nullptr)) scale *= 0.5;
  }
  // The particles each improved group ranks worst take its searched pose.
  const int share =
      std::max(1, static_cast<int>(std::lround(options_.search_share * n)));
  const int lag = options_.smoothing_lag;
  search_order_.resize(n);
  std::vector<int>& order = search_order_;
  search_changed_.assign(n, 0);
  std::array<double, 2> gain{};
  for (int g = 0; g < groups; ++g) {
    // (A group with no finite cost falls back to uniform weights instead.)
    if (!std::isfinite(start_score[g]) ||
        !(best_score[g] <= start_score[g] - options_.search_min_gain)) {
      continue;
    }
    gain[g] = start_score[g] - best_score[g];
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int i, int j) {
      return GroupScore(g, i) > GroupScore(g, j);
    });
    for (int k = 0; k < share; ++k) {
      const int i = order[k];
      dofs(x_[i], g) = dofs(base, g);
      dofs(x_prev_[i], g) = dofs(base, g);
      // Its ancestors are those of the particle the search started from.
      for (int l = 0; l < lag; ++l) {
        const std::size_t from =
            static_cast<std::size_t>(best_index[g]) * lag + l;
        dofs(history_[static_cast<std::size_t>(i) * lag + l], g) =
            dofs(history_[from], g);
      }
      for (int a = 0; a < 2; ++a) {
        if (!options_.partitioned || a == g) proposal_cost_[a][i] = 0.0;
      }
      search_changed_[i] = 1;
    }
  }
  if (gain[0] == 0.0 && gain[1] == 0.0) return gain;
  // Weighted as the others: re-evaluated in full.
  order.clear();
  for (int i = 0; i < n; ++i) {
    if (search_changed_[i] != 0) order.push_back(i);
  }
  pool_->ParallelForDynamic(
      static_cast<int>(order.size()), kEvaluateGrain,
      [&](int begin, int end, int worker) {
        for (int k = begin; k < end; ++k) {
          EvaluateParticle(cost, order[k], worker);
        }
      },
      nullptr);
  return gain;
}

double ParticleFilter::Normalise(std::vector<double>* log_w,
                                 std::vector<double>* w) {
  const int n = static_cast<int>(log_w->size());
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    if (std::isnan((*log_w)[i])) {
      (*log_w)[i] = -std::numeric_limits<double>::infinity();
    }
    best = std::max(best, (*log_w)[i]);
  }
  if (!std::isfinite(best)) {
    // Every particle impossible: fall back to uniform weights.
    std::fill(w->begin(), w->end(), 1.0 / n);
    std::fill(log_w->begin(), log_w->end(), -std::log(static_cast<double>(n)));
    return n;
  }
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    (*w)[i] = std::exp((*log_w)[i] - best);
    sum += (*w)[i];
  }
  double sum_sq = 0.0;
  const double log_sum = std::log(sum);
  for (int i = 0; i < n; ++i) {
    (*w)[i] /= sum;
    sum_sq += (*w)[i] * (*w)[i];
    (*log_w)[i] = (*log_w)[i] - best - log_sum;
  }
  return 1.0 / sum_sq;
}

double ParticleFilter::Weigh(double beta, bool accumulate) {
  const int n = options_.particles;
  auto finite = [](double c) {
    return std::isnan(c) ? std::numeric_limits<double>::infinity() : c;
  };
  if (options_.partitioned) {
    for (int a = 0; a < 2; ++a) {
      for (int i = 0; i < n; ++i) {
        arm_log_w_[a][i] =
            (accumulate ? log_w_[i] : 0.0) -
            beta * (finite(arm_cost_[a][i]) + finite(shared_cost_[i]));
      }
      Normalise(&arm_log_w_[a], &arm_w_[a]);
    }
  }
  for (int i = 0; i < n; ++i) {
    log_w_[i] = (accumulate ? log_w_[i] : 0.0) - beta * finite(cost_[i]);
  }
  return Normalise(&log_w_, &w_);
}

void ParticleFilter::ComputeEstimate() {
  estimate_ = EstimateOf(x_, 1, 0, w_, arm_w_);
  // The weights LaggedEstimate uses until the next step: these, before any
  // resampling that follows.
  if (options_.smoothing_lag > 0) {
    lagged_w_ = w_;
    lagged_arm_w_ = arm_w_;
    lagged_from_scratch_ = false;
  }
}

Pose ParticleFilter::EstimateOf(
    const std::vector<Pose>& states, int stride, int offset,
    const std::vector<double>& w_all,
    const std::array<std::vector<double>, 2>& arm_w) const {
  const int n = options_.particles;
  const auto state = [&](int i) -> const Pose& {
    return states[static_cast<std::size_t>(i) * stride + offset];
  };
  Pose estimate = Pose::Zero();
  if (options_.estimate == EstimateMode::kMap) {
    if (options_.partitioned) {
      for (int a = 0; a < 2; ++a) {
        int best = 0;
        for (int i = 1; i < n; ++i) {
          if (arm_w[a][i] > arm_w[a][best]) best = i;
        }
        estimate.segment<kDofsPerArm>(a * kDofsPerArm) =
            state(best).segment<kDofsPerArm>(a * kDofsPerArm);
      }
    } else {
      int best = 0;
      for (int i = 1; i < n; ++i) {
        if (w_all[i] > w_all[best]) best = i;
      }
      estimate = state(best);
    }
  } else {
    for (int d = 0; d < kNumDofs; ++d) {
      const std::vector<double>& w =
          options_.partitioned ? arm_w[d / kDofsPerArm] : w_all;
      double s = 0.0, c = 0.0;
      for (int i = 0; i < n; ++i) {
        s += w[i] * std::sin(state(i)[d]);
        c += w[i] * std::cos(state(i)[d]);
      }
      estimate[d] = std::atan2(s, c);
    }
  }
  for (int d = 0; d < kNumDofs; ++d) {
    if (model_.fixed[d]) estimate[d] = initial_[d];
  }
  return estimate;
}

Pose ParticleFilter::LaggedEstimate(int lag) const {
  if (lag < 0 || lag > options_.smoothing_lag) {
    throw std::invalid_argument("LaggedEstimate: lag " + std::to_string(lag) +
                                " outside [0, smoothing_lag]");
  }
  if (lag == 0) return estimate_;
  // After a resampling, the weighted ancestors are in scratch_history_.
  return EstimateOf(lagged_from_scratch_ ? scratch_history_ : history_,
                    options_.smoothing_lag, lag - 1, lagged_w_, lagged_arm_w_);
}

void ParticleFilter::Resample(int frame, int layer) {
  const int n = options_.particles;
  const int lag = options_.smoothing_lag;
  Stream rng(StreamKey(options_.seed, static_cast<std::uint64_t>(frame),
                       static_cast<std::uint64_t>(layer), kResampleStream));
  if (options_.partitioned) {
    // One offset per arm, both from the same stream.
    SystematicResample(arm_w_[0], rng.Uniform(), n, &arm_ancestors_[0]);
    SystematicResample(arm_w_[1], rng.Uniform(), n, &arm_ancestors_[1]);
    for (int i = 0; i < n; ++i) {
      for (int a = 0; a < 2; ++a) {
        const int j = arm_ancestors_[a][i];
        scratch_x_[i].segment<kDofsPerArm>(a * kDofsPerArm) =
            x_[j].segment<kDofsPerArm>(a * kDofsPerArm);
        scratch_prev_[i].segment<kDofsPerArm>(a * kDofsPerArm) =
            x_prev_[j].segment<kDofsPerArm>(a * kDofsPerArm);
        for (int l = 0; l < lag; ++l) {
          scratch_history_[static_cast<std::size_t>(i) * lag + l]
              .segment<kDofsPerArm>(a * kDofsPerArm) =
              history_[static_cast<std::size_t>(j) * lag + l]
                  .segment<kDofsPerArm>(a * kDofsPerArm);
        }
      }
    }
    for (int a = 0; a < 2; ++a) {
      std::fill(arm_w_[a].begin(), arm_w_[a].end(), 1.0 / n);
    }
  } else {
    SystematicResample(w_, rng.Uniform(), n, &ancestors_);
    for (int i = 0; i < n; ++i) {
      scratch_x_[i] = x_[ancestors_[i]];
      scratch_prev_[i] = x_prev_[ancestors_[i]];
      const std::size_t j = static_cast<std::size_t>(ancestors_[i]);
      std::copy_n(history_.begin() + j * lag, lag,
                  scratch_history_.begin() + static_cast<std::size_t>(i) * lag);
    }
  }
  x_.swap(scratch_x_);
  x_prev_.swap(scratch_prev_);
  history_.swap(scratch_history_);
  // The flip correction is in the weights just used; annealed layers after
  // this resampling start without it.
  for (int a = 0; a < 2; ++a) {
    std::fill(proposal_cost_[a].begin(), proposal_cost_[a].end(), 0.0);
  }
  std::fill(w_.begin(), w_.end(), 1.0 / n);
  std::fill(log_w_.begin(), log_w_.end(), -std::log(static_cast<double>(n)));
}

FilterStepSummary ParticleFilter::Step(int frame, ParticleCost* cost,
                                       bool measure,
                                       const std::function<void()>* alongside) {
  FilterStepSummary summary;
  auto t0 = std::chrono::steady_clock::now();
  Predict(frame, measure);
  if (!measure) {
    ComputeEstimate();
    double sum_sq = 0.0;
    for (double w : w_) sum_sq += w * w;
    summary.ess = 1.0 / sum_sq;
    summary.resampling_ms = MsSince(t0);
    if (alongside != nullptr) {
      t0 = std::chrono::steady_clock::now();
      (*alongside)();
      summary.weighting_ms = MsSince(t0);
    }
    DropProposals();
    return summary;
  }
  summary.resampling_ms += MsSince(t0);
  const int layers = options_.layers;
  double ess = 0.0;
  for (int l = 0; l < layers; ++l) {
    if (l > 0) {
      t0 = std::chrono::steady_clock::now();
      Resample(frame, l);
      Diffuse(frame, l);
      summary.resampling_ms += MsSince(t0);
    }
    t0 = std::chrono::steady_clock::now();
    Evaluate(cost, l == 0 ? alongside : nullptr);
    if (l == 0 &&
        (options_.search_rounds > 0 || proposal_poses_from_ != nullptr)) {
      summary.search_gain = Search(cost, frame);
    }
    summary.weighting_ms += MsSince(t0);
    t0 = std::chrono::steady_clock::now();
    const double beta = std::pow(options_.anneal_rate, layers - 1 - l);
    ess = Weigh(beta, l == 0);
    summary.resampling_ms += MsSince(t0);
  }
  t0 = std::chrono::steady_clock::now();
  summary.min_cost = *std::min_element(cost_.begin(), cost_.end());
  summary.ess = ess;
  ComputeEstimate();
  if (options_.resample == ResampleMode::kAlways ||
      ess < options_.ess_threshold * options_.particles) {
    Resample(frame, layers);
    summary.resampled = true;
    lagged_from_scratch_ = options_.smoothing_lag > 0;
  }
  summary.resampling_ms += MsSince(t0);
  return summary;
}

}  // namespace qmocap::pf
