#include "tracker/pf/particle_filter.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "tracker/model/error.h"
#include "tracker/pf/rng.h"
#include "tracker/pf/thread_pool.h"

namespace qmocap::pf {
namespace {

// Cost with its minimum at a target pose: sum_d ((x_d - t_d) / s)^2.
class QuadraticCost : public ParticleCost {
 public:
  explicit QuadraticCost(double scale) : scale_(scale) {}
  double Cost(const Pose& pose, int) override {
    return (pose - target).squaredNorm() / (scale_ * scale_) + offset;
  }
  Pose target = Pose::Zero();
  double offset = 0.0;

 private:
  double scale_;
};

Model FreeModel() {
  Model m;
  for (auto& l : m.limits) l = {-3.0, 3.0};
  return m;
}

Pose Target(int k) {
  Pose t;
  for (int d = 0; d < kNumDofs; ++d) t[d] = 0.5 * std::sin(0.05 * k + d);
  return t;
}

TEST(Rng, StreamsDependOnEveryKeyPart) {
  const std::uint64_t a = StreamKey(1, 2, 3, 4);
  EXPECT_NE(a, StreamKey(2, 2, 3, 4));
  EXPECT_NE(a, StreamKey(1, 3, 3, 4));
  EXPECT_NE(a, StreamKey(1, 2, 4, 4));
  EXPECT_NE(a, StreamKey(1, 2, 3, 5));
  Stream s(a);
  double sum = 0.0, sum_sq = 0.0;
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) {
    const double x = s.Normal();
    sum += x;
    sum_sq += x * x;
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.03);
  EXPECT_NEAR(sum_sq / kN, 1.0, 0.05);
}

TEST(ThreadPool, ParallelForCoversEveryIndexOnce) {
  for (int threads : {1, 2, 5}) {
    ThreadPool pool(threads);
    std::vector<int> hits(103, 0);
    pool.ParallelFor(103, [&](int b, int e, int) {
      for (int i = b; i < e; ++i) ++hits[i];
    });
    for (int h : hits) EXPECT_EQ(h, 1);
  }
}

TEST(ThreadPool, RethrowsWorkerException) {
  ThreadPool pool(3);
  EXPECT_THROW(pool.RunOnAll([](int w) {
    if (w == 2) throw std::runtime_error("boom");
  }),
               std::runtime_error);
  // Still usable afterwards.
  int sum = 0;
  std::mutex m;
  pool.RunOnAll([&](int w) {
    std::lock_guard<std::mutex> lock(m);
    sum += w;
  });
  EXPECT_EQ(sum, 3);
}

TEST(SystematicResample, FollowsTheWeights) {
  std::vector<double> w = {0.0, 0.5, 0.0, 0.25, 0.25};
  std::vector<int> a;
  SystematicResample(w, 0.3, 8, &a);
  int counts[5] = {};
  for (int i : a) ++counts[i];
  EXPECT_EQ(counts[0], 0);
  EXPECT_EQ(counts[1], 4);
  EXPECT_EQ(counts[2], 0);
  EXPECT_EQ(counts[3], 2);
  EXPECT_EQ(counts[4], 2);
}

TEST(CircularMean, AveragesAcrossPi) {
  const double pi = std::numbers::pi;
  const std::vector<double> angles = {pi - 0.1, -pi + 0.1};
  const std::vector<double> w = {0.5, 0.5};
  EXPECT_NEAR(std::abs(CircularMean(angles, w)), pi, 1e-9);
  EXPECT_NEAR(CircularMean({0.1, 0.3}, {0.5, 0.5}), 0.2, 1e-3);
}

TEST(ParticleFilter, TracksAMovingMinimum) {
  ThreadPool pool(2);
  ParticleFilterOptions o;
  o.particles = 300;
  o.process_noise = ParticleFilterOptions::UniformNoise(0.04);
  ParticleFilter f(FreeModel(), o, &pool);
  QuadraticCost cost(0.05);
  f.Initialise(Target(0));
  double max_err = 0.0;
  for (int k = 1; k < 60; ++k) {
    cost.target = Target(k);
    const FilterStepSummary s = f.Step(k, &cost);
    EXPECT_GT(s.ess, 1.0);
    EXPECT_LE(s.ess, o.particles + 1e-9);
    if (k > 5) {
      max_err =
          std::max(max_err, (f.estimate() - cost.target).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(max_err, 0.08);
}

TEST(ParticleFilter, SameSeedSameResultWhateverTheThreadCount) {
  std::vector<Pose> runs[3];
  const int threads[3] = {1, 2, 7};
  for (int r = 0; r < 3; ++r) {
    ThreadPool pool(threads[r]);
    ParticleFilterOptions o;
    o.particles = 97;
    o.seed = 42;
    o.estimate_fraction = 0.2;
    o.layers = 2;
    ParticleFilter f(FreeModel(), o, &pool);
    QuadraticCost cost(0.1);
    f.Initialise(Target(0));
    for (int k = 1; k < 15; ++k) {
      cost.target = Target(k);
      f.Step(k, &cost);
      runs[r].push_back(f.estimate());
    }
  }
  for (int r = 1; r < 3; ++r) {
    ASSERT_EQ(runs[r].size(), runs[0].size());
    for (std::size_t k = 0; k < runs[0].size(); ++k) {
      for (int d = 0; d < kNumDofs; ++d) {
        EXPECT_EQ(runs[r][k][d], runs[0][k][d]) << "threads " << threads[r];
      }
    }
  }
}

TEST(ParticleFilter, DifferentSeedsDiffer) {
  Pose last[2];
  for (int s = 0; s < 2; ++s) {
    ThreadPool pool(1);
    ParticleFilterOptions o;
    o.particles = 50;
    o.seed = 1 + s;
    ParticleFilter f(FreeModel(), o, &pool);
    QuadraticCost cost(0.1);
    f.Initialise(Pose::Zero());
    f.Step(1, &cost);
    last[s] = f.estimate();
  }
  EXPECT_NE(last[0], last[1]);
}

TEST(ParticleFilter, HugeCostsDoNotUnderflow) {
  ThreadPool pool(1);
  ParticleFilterOptions o;
  o.particles = 500;
  ParticleFilter f(FreeModel(), o, &pool);
  QuadraticCost cost(0.01);
  cost.offset = 1e6;  // exp(-1e6) is 0 in double: only log weights survive
  cost.target = Pose::Constant(0.05);
  f.Initialise(Pose::Zero());
  const FilterStepSummary s = f.Step(1, &cost);
  EXPECT_TRUE(std::isfinite(s.ess));
  EXPECT_GE(s.ess, 1.0);
  for (int d = 0; d < kNumDofs; ++d)
    EXPECT_TRUE(std::isfinite(f.estimate()[d]));
  // The best particles win: the estimate moved towards the target.
  EXPECT_LT((f.estimate() - cost.target).norm(),
            (Pose::Zero() - cost.target).norm());
}

TEST(ParticleFilter, AllInfiniteCostsFallBackToUniform) {
  class Inf : public ParticleCost {
    double Cost(const Pose&, int) override {
      return std::numeric_limits<double>::infinity();
    }
  } cost;
  ThreadPool pool(1);
  ParticleFilterOptions o;
  o.particles = 20;
  ParticleFilter f(FreeModel(), o, &pool);
  f.Initialise(Pose::Zero());
  const FilterStepSummary s = f.Step(1, &cost);
  EXPECT_DOUBLE_EQ(s.ess, 20.0);
}

TEST(ParticleFilter, FixedDofsStayAndLimitsHold) {
  Model m;
  for (int d = 4; d < 8; ++d) m.fixed[d] = true;
  ThreadPool pool(1);
  ParticleFilterOptions o;
  o.particles = 200;
  o.process_noise = ParticleFilterOptions::UniformNoise(0.5);  // large
  ParticleFilter f(m, o, &pool);
  QuadraticCost cost(10.0);
  Pose init = Pose::Constant(0.3);
  f.Initialise(init);
  for (int k = 1; k < 10; ++k) {
    f.Step(k, &cost);
    for (const Pose& p : f.particles()) {
      for (int d = 0; d < kNumDofs; ++d) {
        EXPECT_GE(p[d], m.limits[d].min);
        EXPECT_LE(p[d], m.limits[d].max);
        if (d >= 4) {
          EXPECT_EQ(p[d], 0.3);
        }
      }
    }
    for (int d = 4; d < 8; ++d) EXPECT_EQ(f.estimate()[d], 0.3);
  }
}

TEST(ParticleFilter, EssModeKeepsWeightsBetweenFrames) {
  ThreadPool pool(1);
  ParticleFilterOptions o;
  o.particles = 100;
  o.resample = ResampleMode::kEss;
  o.ess_threshold = 0.0;  // never resample
  ParticleFilter f(FreeModel(), o, &pool);
  QuadraticCost cost(1.0);
  f.Initialise(Pose::Zero());
  const FilterStepSummary s1 = f.Step(1, &cost);
  EXPECT_FALSE(s1.resampled);
  double max_w = 0.0;
  for (double w : f.weights()) max_w = std::max(max_w, w);
  EXPECT_GT(max_w, 1.0 / 100);  // not uniform
}

TEST(ParticleFilter, PredictOnlyStepDoesNotMeasure) {
  class Throws : public ParticleCost {
    double Cost(const Pose&, int) override {
      throw std::logic_error("measured");
    }
  } cost;
  ThreadPool pool(1);
  ParticleFilterOptions o;
  o.particles = 10;
  ParticleFilter f(FreeModel(), o, &pool);
  f.Initialise(Pose::Zero());
  EXPECT_NO_THROW(f.Step(1, &cost, false));
}

// The spread of one prediction from a single state: sigma, or
// wide_noise_scale * sigma for the wide share of the particles.
double PredictedSpread(double wide_fraction) {
  ThreadPool pool(1);
  ParticleFilterOptions o;
  o.particles = 4000;
  o.process_noise = ParticleFilterOptions::UniformNoise(0.01);
  o.wide_fraction = wide_fraction;
  o.wide_noise_scale = 3.0;
  ParticleFilter f(FreeModel(), o, &pool);
  f.Initialise(Pose::Zero());
  f.Step(1, nullptr, false);
  double sum2 = 0.0;
  for (const Pose& p : f.particles()) sum2 += p.squaredNorm();
  return std::sqrt(sum2 / (o.particles * kNumDofs));
}

TEST(ParticleFilter, WideFractionMixesTheProcessNoise) {
  EXPECT_NEAR(PredictedSpread(0.0), 0.01, 0.0005);
  EXPECT_NEAR(PredictedSpread(1.0), 0.03, 0.0015);
  // A mixture: variance (1 - f) sigma^2 + f (3 sigma)^2.
  EXPECT_NEAR(PredictedSpread(0.25), 0.01 * std::sqrt(0.75 + 0.25 * 9.0),
              0.001);
}

// QuadraticCost split by arm (no shared terms), safe to call concurrently.
class ArmQuadraticCost : public ParticleCost {
 public:
  explicit ArmQuadraticCost(double scale) : scale_(scale) {}
  double Cost(const Pose& pose, int worker) override {
    double shared = 0.0;
    std::array<double, 2> arm;
    CostParts(pose, worker, &shared, &arm);
    return shared + arm[0] + arm[1];
  }
  void CostParts(const Pose& pose, int, double* shared,
                 std::array<double, 2>* arm) override {
    *shared = 0.0;
    for (int a = 0; a < 2; ++a) (*arm)[a] = ArmCost(pose, a);
  }
  double ArmCost(const Pose& pose, int a) const {
    return (pose - target).segment<kDofsPerArm>(a * kDofsPerArm).squaredNorm() /
           (scale_ * scale_);
  }
  Pose target = Pose::Zero();

 private:
  double scale_;
};

// ArmQuadraticCost (scale 0.1) recording every pose it is asked about in
// call order (with one worker: particle order).
class RecordingArmCost : public ArmQuadraticCost {
 public:
  RecordingArmCost() : ArmQuadraticCost(0.1) {}
  void CostParts(const Pose& pose, int worker, double* shared,
                 std::array<double, 2>* arm) override {
    poses.push_back(pose);
    ArmQuadraticCost::CostParts(pose, worker, shared, arm);
  }
  std::vector<Pose> poses;
};

// LaggedEstimate against the genealogy rebuilt from outside: the weighted
// particles of every frame (as the cost saw them), the particles after each
// resampling, and each resampled particle's parent found by its state.
void CheckLaggedEstimates(bool partitioned) {
  ThreadPool pool(1);
  ParticleFilterOptions o;
  o.particles = 40;
  o.seed = 7;
  o.partitioned = partitioned;
  o.smoothing_lag = 3;
  o.process_noise = ParticleFilterOptions::UniformNoise(0.05);
  ParticleFilter f(FreeModel(), o, &pool);
  RecordingArmCost cost;
  f.Initialise(Target(0));
  // pre[t]: the weighted particles of frame t; post[t]: after resampling.
  std::vector<std::vector<Pose>> pre(1), post(1, f.particles());
  int checked = 0;
  for (int k = 1; k < 12; ++k) {
    cost.target = Target(k);
    cost.poses.clear();
    f.Step(k, &cost);
    ASSERT_EQ(cost.poses.size(), static_cast<std::size_t>(o.particles));
    pre.push_back(cost.poses);
    post.push_back(f.particles());
    // Groups of DOFs resampled together: each arm, or the whole pose.
    const int groups = partitioned ? 2 : 1;
    const int width = partitioned ? kDofsPerArm : kNumDofs;
    for (int l = 1; l <= o.smoothing_lag; ++l) {
      const Pose lagged = f.LaggedEstimate(l);
      for (int g = 0; g < groups; ++g) {
        const int first = g * width;
        std::vector<double> w(o.particles);
        double best = std::numeric_limits<double>::infinity();
        for (int j = 0; j < o.particles; ++j) {
          w[j] = partitioned
                     ? cost.ArmCost(pre[k][j], g)
                     : cost.ArmCost(pre[k][j], 0) + cost.ArmCost(pre[k][j], 1);
          best = std::min(best, w[j]);
        }
        double sum = 0.0;
        for (double& x : w) sum += (x = std::exp(-(x - best)));
        std::vector<Pose> ancestor(o.particles);
        for (int j = 0; j < o.particles; ++j) {
          // pre[k][j] was predicted from post[k - 1][j]; post[t][i] is a
          // copy of some pre[t][m], whose parent is post[t - 1][m].
          int index = j;
          for (int t = k - 1; t > std::max(k - l, 0); --t) {
            int parent = -1;
            for (int m = 0; m < o.particles; ++m) {
              if (pre[t][m].segment(first, width) ==
                  post[t][index].segment(first, width)) {
                parent = m;
              }
            }
            ASSERT_GE(parent, 0) << "frame " << t;
            index = parent;
          }
          ancestor[j] = post[std::max(k - l, 0)][index];
        }
        for (int d = first; d < first + width; ++d) {
          double sn = 0.0, cs = 0.0;
          for (int j = 0; j < o.particles; ++j) {
            sn += w[j] / sum * std::sin(ancestor[j][d]);
            cs += w[j] / sum * std::cos(ancestor[j][d]);
          }
          EXPECT_NEAR(lagged[d], std::atan2(sn, cs), 1e-9)
              << "frame " << k << " lag " << l << " dof " << d;
          ++checked;
        }
      }
    }
    EXPECT_EQ(f.LaggedEstimate(0), f.estimate());
  }
  EXPECT_EQ(checked, 11 * 3 * kNumDofs);
}

TEST(ParticleFilter, LaggedEstimatesFollowTheGenealogy) {
  CheckLaggedEstimates(false);
}

TEST(ParticleFilter, LaggedEstimatesFollowEachArmsGenealogy) {
  CheckLaggedEstimates(true);
}

TEST(ParticleFilter, SmoothingLeavesTheFilterUnchanged) {
  std::vector<Pose> runs[2];
  for (int r = 0; r < 2; ++r) {
    ThreadPool pool(2);
    ParticleFilterOptions o;
    o.particles = 80;
    o.smoothing_lag = r == 0 ? 0 : 5;
    ParticleFilter f(FreeModel(), o, &pool);
    QuadraticCost cost(0.1);
    f.Initialise(Target(0));
    for (int k = 1; k < 20; ++k) {
      cost.target = Target(k);
      f.Step(k, &cost, k % 7 != 0);
      runs[r].push_back(f.estimate());
      for (const Pose& p : f.particles()) runs[r].push_back(p);
    }
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t i = 0; i < runs[0].size(); ++i) {
    EXPECT_EQ(runs[0][i], runs[1][i]) << i;
  }
}

// A target drifting at constant speed, seen through a likelihood that is
// broad against the process noise: the filter's estimate of frame t, a
// prediction corrected by a weak measurement, trails the target. The
// smoothed estimate of frame t also weighs the frames after it, which tell
// the lineages that kept up from those that fell behind. (Where the
// likelihood is sharp against the noise, the weights pick few lineages and
// smoothing adds their noise instead: docs/tracker.md.)
TEST(ParticleFilter, SmoothedEstimatesCatchUpWithADriftingTarget) {
  ThreadPool pool(2);
  ParticleFilterOptions o;
  o.particles = 300;
  o.smoothing_lag = 4;
  o.process_noise = ParticleFilterOptions::UniformNoise(0.05);
  ParticleFilter f(FreeModel(), o, &pool);
  QuadraticCost cost(0.4);
  const auto target = [](int k) {
    Pose p;
    for (int d = 0; d < kNumDofs; ++d) {
      p[d] = (d % 2 ? 0.005 : -0.005) * k + 0.3 * std::sin(0.1 * k + d);
    }
    return p;
  };
  f.Initialise(target(0));
  std::vector<Pose> filtered(1, f.estimate());
  double filtered_err = 0.0, smoothed_err = 0.0;
  for (int k = 1; k < 120; ++k) {
    cost.target = target(k);
    f.Step(k, &cost);
    filtered.push_back(f.estimate());
    const int t = k - o.smoothing_lag;
    if (t >= 5) {
      filtered_err += (filtered[t] - target(t)).norm();
      smoothed_err += (f.LaggedEstimate(o.smoothing_lag) - target(t)).norm();
    }
  }
  EXPECT_LT(smoothed_err, 0.8 * filtered_err);
  EXPECT_THROW(f.LaggedEstimate(5), std::invalid_argument);
  EXPECT_THROW(f.LaggedEstimate(-1), std::invalid_argument);
}

// The right arm's largest joint error after each of `frames` steps towards
// a target that jumped 0.3 rad on every right-arm DOF (15 process-noise
// deviations) at frame 1; the left arm's target stays.
std::vector<double> ErrorsAfterAJump(
    const ParticleFilterOptions& o, int frames,
    std::vector<std::array<double, 2>>* gains = nullptr) {
  ThreadPool pool(2);
  ParticleFilter f(FreeModel(), o, &pool);
  ArmQuadraticCost cost(0.05);
  f.Initialise(Pose::Zero());
  cost.target.head<kDofsPerArm>().setConstant(0.3);
  std::vector<double> errors;
  for (int k = 1; k <= frames; ++k) {
    const FilterStepSummary step = f.Step(k, &cost);
    if (gains != nullptr) gains->push_back(step.search_gain);
    errors.push_back(
        (f.estimate() - cost.target).head<kDofsPerArm>().cwiseAbs().maxCoeff());
    // Without partitions the left arm shares the right arm's weights.
    EXPECT_LT(f.estimate().tail<kDofsPerArm>().cwiseAbs().maxCoeff(),
              o.partitioned ? 0.05 : 0.15);
  }
  return errors;
}

ParticleFilterOptions JumpOptions() {
  ParticleFilterOptions o;
  o.particles = 200;
  o.seed = 5;
  o.smoothing_lag = 0;
  o.process_noise = ParticleFilterOptions::UniformNoise(0.02);
  return o;
}

TEST(ParticleFilter, SearchCatchesUpWithAJumpTheNoiseCannotFollow) {
  ParticleFilterOptions o = JumpOptions();
  std::vector<std::array<double, 2>> gains;
  const std::vector<double> plain = ErrorsAfterAJump(o, 4, &gains);
  EXPECT_EQ(gains[0][0], 0.0);  // off
  o.search_rounds = 3;
  gains.clear();
  const std::vector<double> searched = ErrorsAfterAJump(o, 4, &gains);
  // The noise alone covers a few hundredths of a radian per frame.
  EXPECT_GT(plain.back(), 0.15);
  EXPECT_LT(searched.back(), 0.5 * plain.back());
  EXPECT_LT(searched.back(), 0.1);
  // The right arm's search paid on the first frame; the left arm, already
  // at its target, never gains the 2 the search needs.
  EXPECT_GE(gains[0][0], o.search_min_gain);
  for (const auto& g : gains) EXPECT_EQ(g[1], 0.0);
}

TEST(ParticleFilter, SearchHandsItsPoseToASingleParticle) {
  ParticleFilterOptions o = JumpOptions();
  o.particles = 1;
  o.search_rounds = 4;
  const std::vector<double> searched = ErrorsAfterAJump(o, 4);
  EXPECT_LT(searched.back(), 0.1);
}

TEST(ParticleFilter, SearchWithoutPartitionsSearchesTheWholePose) {
  ParticleFilterOptions o = JumpOptions();
  o.partitioned = false;
  std::vector<std::array<double, 2>> gains;
  const std::vector<double> plain = ErrorsAfterAJump(o, 4);
  o.search_rounds = 3;
  const std::vector<double> searched = ErrorsAfterAJump(o, 4, &gains);
  EXPECT_GT(plain.back(), 0.15);
  EXPECT_LT(searched.back(), 0.1);
  EXPECT_GE(gains[0][0], o.search_min_gain);
  for (const auto& g : gains) EXPECT_EQ(g[1], 0.0);
}

TEST(ParticleFilter, SearchBelowItsGainLeavesTheFilterUnchanged) {
  // The search draws from its own streams: when it finds nothing worth
  // taking, the filter runs as without it, bit for bit.
  ParticleFilterOptions o = JumpOptions();
  const std::vector<double> plain = ErrorsAfterAJump(o, 3);
  o.search_rounds = 2;
  o.search_min_gain = 1e12;
  const std::vector<double> gated = ErrorsAfterAJump(o, 3);
  ASSERT_EQ(gated.size(), plain.size());
  for (std::size_t k = 0; k < plain.size(); ++k) EXPECT_EQ(gated[k], plain[k]);
}

// With and without proposals (SetSearchProposals) on every frame.
TEST(ParticleFilter, SearchIsDeterministicWhateverTheThreadCount) {
  for (const bool proposals : {false, true}) {
    SCOPED_TRACE(proposals ? "proposals" : "random rounds only");
    std::vector<Pose> runs[3];
    const int threads[3] = {1, 2, 5};
    for (int r = 0; r < 3; ++r) {
      ThreadPool pool(threads[r]);
      ParticleFilterOptions o = JumpOptions();
      o.particles = 61;
      o.search_rounds = 3;
      o.search_candidates = 13;
      o.smoothing_lag = 2;
      ParticleFilter f(FreeModel(), o, &pool);
      ArmQuadraticCost cost(0.05);
      f.Initialise(Pose::Zero());
      for (int k = 1; k < 8; ++k) {
        cost.target = 3.0 * Target(k);
        if (proposals) {
          std::vector<Pose> poses;
          std::vector<Side> sides;
          for (int c = 0; c < 9; ++c) {
            poses.push_back(cost.target + 0.02 * (c - 4) * Pose::Ones());
            sides.push_back(c % 2 == 0 ? Side::kRight : Side::kLeft);
          }
          f.SetSearchProposals(poses, sides);
        }
        f.Step(k, &cost);
        runs[r].push_back(f.LaggedEstimate(2));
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
}

// A step with one proposal at the jumped target of the right arm (and, for
// the left arm, one far from its target) and no random rounds.
TEST(ParticleFilter, SearchProposalsAreTakenWhereTheyPay) {
  ParticleFilterOptions o = JumpOptions();
  ThreadPool pool(2);
  ParticleFilter f(FreeModel(), o, &pool);
  ArmQuadraticCost cost(0.05);
  f.Initialise(Pose::Zero());
  cost.target.head<kDofsPerArm>().setConstant(0.3);
  Pose right = Pose::Zero();
  right.head<kDofsPerArm>().setConstant(0.3);
  Pose left = Pose::Zero();
  left.tail<kDofsPerArm>().setConstant(1.0);
  f.SetSearchProposals({right, left}, {Side::kRight, Side::kLeft});
  const FilterStepSummary step = f.Step(1, &cost);
  // The right arm's proposal beats every particle by far more than
  // min_gain; the left arm's is worse than staying.
  EXPECT_GE(step.search_gain[0], o.search_min_gain);
  EXPECT_EQ(step.search_gain[1], 0.0);
  EXPECT_LT(
      (f.estimate() - cost.target).head<kDofsPerArm>().cwiseAbs().maxCoeff(),
      0.05);
  EXPECT_LT(f.estimate().tail<kDofsPerArm>().cwiseAbs().maxCoeff(), 0.05);
  // Used once: the next step has none (and no rounds), so gains nothing.
  const FilterStepSummary next = f.Step(2, &cost);
  EXPECT_EQ(next.search_gain[0], 0.0);
  EXPECT_EQ(next.search_gain[1], 0.0);
  EXPECT_THROW(f.SetSearchProposals({right}, {}), std::invalid_argument);
}

TEST(ParticleFilter, SearchProposalsAreDroppedBySkippedFrames) {
  ParticleFilterOptions o = JumpOptions();
  ThreadPool pool(1);
  ParticleFilter f(FreeModel(), o, &pool);
  ArmQuadraticCost cost(0.05);
  f.Initialise(Pose::Zero());
  Pose right = Pose::Zero();
  right.head<kDofsPerArm>().setConstant(0.3);
  cost.target = right;
  f.SetSearchProposals({right}, {Side::kRight});
  f.Step(1, &cost, /*measure=*/false);
  const FilterStepSummary step = f.Step(2, &cost);
  EXPECT_EQ(step.search_gain[0], 0.0);
}

// Check() of `o` throws an InputError whose message names `field`.
void ExpectRejectedNaming(const ParticleFilterOptions& o,
                          const std::string& field) {
  try {
    o.Check("x.yaml");
    FAIL() << field << " accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(ParticleFilterOptions, CheckNamesTheField) {
  ParticleFilterOptions o;
  o.particles = 0;
  ExpectRejectedNaming(o, "particles");
  o = ParticleFilterOptions{};
  o.process_noise[3] = std::nan("");
  EXPECT_THROW(o.Check(), InputError);
  o = ParticleFilterOptions{};
  o.layers = 0;
  EXPECT_THROW(o.Check(), InputError);
  o = ParticleFilterOptions{};
  o.smoothing_lag = ParticleFilterOptions::kMaxSmoothingLag + 1;
  ExpectRejectedNaming(o, "filter.smoothing_lag");
  o.smoothing_lag = -1;
  ExpectRejectedNaming(o, "filter.smoothing_lag");
  o = ParticleFilterOptions{};
  o.wide_fraction = 1.5;
  ExpectRejectedNaming(o, "filter.wide_fraction");
  o = ParticleFilterOptions{};
  o.search_rounds = -1;
  ExpectRejectedNaming(o, "filter.search.rounds");
  o = ParticleFilterOptions{};
  o.search_candidates = 0;
  ExpectRejectedNaming(o, "filter.search.candidates");
  o = ParticleFilterOptions{};
  o.search_scale = 0.0;
  ExpectRejectedNaming(o, "filter.search.scale");
  o = ParticleFilterOptions{};
  o.search_min_gain = std::nan("");
  ExpectRejectedNaming(o, "filter.search.min_gain");
  o = ParticleFilterOptions{};
  o.search_share = 0.0;
  ExpectRejectedNaming(o, "filter.search.share");
}

}  // namespace
}  // namespace qmocap::pf
