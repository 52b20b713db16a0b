// SIR particle filter over the model's joint angles (section IV).
//
// State of a particle: [x_k, x_{k-1}] (eq. 11). Prediction is the damped
// second-order auto-regression
//   x_{k+1} = x_k + a (x_k - x_{k-1}) + w,   w ~ N(0, diag(sigma^2)),
// i.e. A = [[(1+a) I, -a I], [I, 0]] in eq. (11), with per-DOF noise sigma,
// reflected into the joint limits; fixed DOFs keep their initial value.
// Weights are kept in the log domain (eq. 16 is exp(-cost)), so sharp costs
// and many particles never underflow.
//
// Beyond the paper, all off by default:
//   * `estimate_fraction`: a fraction of the particles is drawn around the
//     previous estimate instead of from its own dynamics (recovers from
//     drift);
//   * `layers` > 1: annealed layers (Deutscher et al., ref. [7]) - weight with
//     cost * beta_l, resample, diffuse with shrinking noise, repeat;
//   * `flip_fraction`: kinematic depth flips of an arm (depth_flip.h) as a
//     proposal, with the importance-weight correction of `flip_prior`;
//   * `search_rounds` > 0: a local search from each arm's best particle
//     after the weighting (on in the tracker's defaults, config.h), which
//     also weighs the caller's proposals (SetSearchProposals; the tracker's
//     come from the hands' colour, hand_proposals.h).
//
// Determinism: every particle draws from its own stream keyed by
// (seed, frame, layer, particle), every search candidate from one keyed by
// (seed, frame, round, candidate); costs are evaluated in parallel into
// per-particle slots; every sum, the search's choices and the resampling
// run on one thread in particle order. Same seed, same output, whatever the
// thread count.
#ifndef QMOCAP_TRACKER_PF_PARTICLE_FILTER_H_
#define QMOCAP_TRACKER_PF_PARTICLE_FILTER_H_

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tracker/model/dof.h"
#include "tracker/model/model.h"
#include "tracker/pf/thread_pool.h"

namespace qmocap::pf {

// The measurement: cost (minus log-likelihood, eq. 16) of a pose.
class ParticleCost {
 public:
  virtual ~ParticleCost() = default;
  // Called by worker `worker` (0 .. threads-1) only; calls with distinct
  // workers run concurrently, so per-worker scratch must be indexed by it.
  virtual double Cost(const Pose& pose, int worker) = 0;
  // The cost split into the terms of each arm alone and the rest (shared
  // terms, e.g. arm-against-arm collision): Cost = shared + arm[0] + arm[1].
  // Used by partitioned resampling; the default puts everything in shared.
  virtual void CostParts(const Pose& pose, int worker, double* shared,
                         std::array<double, 2>* arm) {
    *shared = Cost(pose, worker);
    *arm = {0.0, 0.0};
  }
};

enum class ResampleMode { kAlways, kEss };
enum class EstimateMode { kMean, kMap };

struct ParticleFilterOptions {
  int particles = 500;
  std::uint64_t seed = 1;
  ResampleMode resample = ResampleMode::kAlways;
  // With kEss: resample when ESS < ess_threshold * particles.
  double ess_threshold = 0.5;
  EstimateMode estimate = EstimateMode::kMean;
  // Velocity factor a of the AR(2) model (0: random walk, 1: constant
  // velocity).
  double ar_damping = 0.5;
  // Per-DOF standard deviation of w, radians.
  std::array<double, kNumDofs> process_noise = UniformNoise(0.05);
  // Beyond-paper: the process noise w is a mixture; this share of the
  // particles draws it with wide_noise_scale times the deviation, so that a
  // few hypotheses follow moves faster than the noise allows (0 = off).
  double wide_fraction = 0.0;
  double wide_noise_scale = 3.0;
  // Fraction of particles drawn around the previous estimate (beyond-paper).
  double estimate_fraction = 0.0;
  // Noise of those particles, as a multiple of process_noise.
  double estimate_noise_scale = 1.0;
  // Annealing layers (beyond-paper; 1 = plain SIR).
  int layers = 1;
  // Layer l (0-based, of L) weights with beta_l = anneal_rate^(L-1-l).
  double anneal_rate = 0.5;
  // Noise of the diffusion before layer l >= 1: process_noise *
  // anneal_noise^l.
  double anneal_noise = 0.5;
  // Partitioned resampling (beyond-paper, MacCormick and Isard's partitioned
  // sampling applied to the two arms): each arm's DOFs are resampled by the
  // weights of that arm's own cost terms plus the shared ones, so a particle
  // with a good right arm and a bad left arm passes on its right arm. The
  // estimate of each arm is the mean under that arm's weights.
  bool partitioned = true;
  // Beyond-paper kinematic jumps (depth_flip.h): each frame, each fully free
  // arm of a particle is replaced with probability flip_fraction by one of
  // its depth flips (chosen uniformly, with zero velocity) before the
  // dynamics. Needs the camera centre (SetCameraCentre); 0 = off.
  double flip_fraction = 0.0;
  // Prior probability per frame and arm of a depth flip in the motion model.
  // The flips are a proposal; the importance weight corrects for it: a
  // flipped arm is charged log(flip_fraction / flip_prior), the others
  // log((1 - flip_fraction) / (1 - flip_prior)), so a flip wins only where
  // the image favours it clearly. flip_prior = flip_fraction: no charge.
  double flip_prior = 0.002;
  // Beyond-paper fixed-lag smoothing over the particle genealogy: every
  // particle carries the states of its ancestors over the last
  // `smoothing_lag` frames, copied with it when it is resampled, so the
  // weights of frame k give an estimate of frame k - l (LaggedEstimate) that
  // also draws on frames k - l + 1 .. k. 0 = off.
  int smoothing_lag = 4;
  static constexpr int kMaxSmoothingLag = 30;
  // Beyond-paper local search (a small random search after the weighting,
  // started from each arm's best particle): in each of `search_rounds`
  // rounds, `search_candidates` poses are drawn around the current best of
  // each arm with search_scale times the process noise (halved after a
  // round that found nothing better), both arms moved in every candidate,
  // and each arm keeps the lowest-cost candidate by its own terms plus the
  // shared ones. Where an arm ends at least `search_min_gain` below its best
  // particle, the `search_share` of the particles that arm ranks worst take
  // the found pose (zero velocity, the best particle's ancestors) and are
  // weighted like the others. Motion faster than the process noise leaves
  // the cloud behind an arm that the image still shows; the search catches
  // up. It draws from its own streams, so where it takes nothing the filter
  // runs as without it. Without `partitioned`, the whole pose is searched by
  // the whole cost. 0 rounds = off.
  int search_rounds = 0;
  int search_candidates = 32;
  double search_scale = 4.0;  // times the process noise
  double search_min_gain = 2.0;
  double search_share = 0.05;

  static std::array<double, kNumDofs> UniformNoise(double sigma);
  // Throws InputError naming the field (with `source` as file).
  void Check(const std::string& source = "tracker config") const;
};

struct FilterStepSummary {
  double ess = 0.0;  // effective sample size after weighting, 1/sum(w^2)
  bool resampled = false;
  double min_cost = 0.0;
  // Per arm: how much lower the local search took that arm's cost (its
  // terms plus the shared ones) than the best particle's; 0 where it took
  // nothing (or is off). Without partitioned resampling, [0] is the gain on
  // the whole cost and [1] is 0.
  std::array<double, 2> search_gain{};
  double weighting_ms = 0.0;   // wall time, `alongside` included
  double resampling_ms = 0.0;  // prediction, normalisation and resampling
};

class ParticleFilter {
 public:
  // `pool` must outlive the filter; costs are evaluated on its workers.
  ParticleFilter(const Model& model, ParticleFilterOptions options,
                 ThreadPool* pool);

  // The camera centre in the body frame, for the depth flips.
  void SetCameraCentre(const Eigen::Vector3d& camera_in_world) {
    camera_in_world_ = camera_in_world;
  }

  // All particles at `pose` (clamped to the limits) with zero velocity.
  void Initialise(const Pose& pose);

  // One frame: predict, then (if `measure`) weight by `cost`, estimate and
  // resample. Without a measurement the filter only predicts (a skipped
  // frame) and the estimate is the mean of the prediction. `alongside`, when
  // given, is run once on one worker while the others start on the weighting
  // (or, without a measurement, before returning): other work of the frame
  // that would leave workers idle, such as the next frame's first feature
  // stage. It must not touch the filter or what `cost` reads.
  FilterStepSummary Step(int frame, ParticleCost* cost, bool measure = true,
                         const std::function<void()>* alongside = nullptr);

  // Extra candidates for the next Step's local search (hand_proposals.h):
  // pose i moves arm sides[i] (with partitioned resampling; otherwise the
  // whole pose is a candidate). They are weighed before the random rounds,
  // which then start from the best of them where it beats the best
  // particle; the search's min_gain rule decides as for the others. Used by
  // one Step, then dropped. The search runs for them even with
  // search_rounds 0.
  void SetSearchProposals(std::vector<Pose> poses, std::vector<Side> sides);
  // The same, read only when the search runs, after the weighting and its
  // `alongside` (Step), which may fill them: both must stay valid until the
  // next Step returns. The sizes must agree by then.
  void SetSearchProposalsFrom(const std::vector<Pose>* poses,
                              const std::vector<Side>* sides);

  const Pose& estimate() const { return estimate_; }
  // The estimate of the frame `lag` steps back (0 <= lag <= smoothing_lag)
  // under the current weights: the weighted circular mean of the particles'
  // ancestors there (with EstimateMode::kMap, the best particle's ancestor),
  // per arm with partitioned resampling. LaggedEstimate(0) is estimate().
  // Before `lag` steps have passed since Initialise, the ancestors are the
  // initial pose.
  Pose LaggedEstimate(int lag) const;
  int size() const { return options_.particles; }
  const std::vector<Pose>& particles() const { return x_; }
  // Normalised weights (sum 1).
  const std::vector<double>& weights() const { return w_; }
  const ParticleFilterOptions& options() const { return options_; }

 private:
  void Predict(int frame, bool measure);
  void Diffuse(int frame, int layer);
  void Evaluate(ParticleCost* cost, const std::function<void()>* alongside);
  // cost_ (and with partitioned resampling the arms' and shared costs) of
  // particle i.
  void EvaluateParticle(ParticleCost* cost, int i, int worker);
  // The local search (ParticleFilterOptions::search_rounds) after Evaluate
  // of `frame`; returns the gain taken per arm
  // (FilterStepSummary::search_gain).
  std::array<double, 2> Search(ParticleCost* cost, int frame);
  void DropProposals();
  // The cost that resamples group `group` of particle i: with partitioned
  // resampling, arm `group`'s terms plus the shared ones; else the total.
  double GroupScore(int group, int i) const;
  // log_w_ += -beta * cost_, normalise into w_ (and the arms' weights);
  // returns ESS.
  double Weigh(double beta, bool accumulate);
  static double Normalise(std::vector<double>* log_w, std::vector<double>* w);
  void ComputeEstimate();
  // The estimate (as ComputeEstimate) over the states
  // states[i * stride + offset] of particles i.
  Pose EstimateOf(const std::vector<Pose>& states, int stride, int offset,
                  const std::vector<double>& w,
                  const std::array<std::vector<double>, 2>& arm_w) const;
  void Resample(int frame, int layer);
  Pose Reflect(Pose p) const;

  Model model_;
  ParticleFilterOptions options_;
  std::optional<Eigen::Vector3d> camera_in_world_;
  std::array<bool, 2> arm_free_{};
  ThreadPool* pool_;
  Pose initial_ = Pose::Zero();
  Pose estimate_ = Pose::Zero();
  std::vector<Pose> x_, x_prev_;
  std::vector<Pose> scratch_x_, scratch_prev_;
  // Smoothing: history_[i * smoothing_lag + l] is the state of particle i's
  // ancestor l + 1 frames back.
  std::vector<Pose> history_, scratch_history_;
  // The weights of the last estimate, before the resampling that followed
  // it (if any; then its ancestors are in scratch_history_).
  std::vector<double> lagged_w_;
  std::array<std::vector<double>, 2> lagged_arm_w_;
  bool lagged_from_scratch_ = false;
  std::vector<double> cost_, log_w_, w_;
  std::vector<double> shared_cost_;
  // Importance correction of the flip proposal, per arm and particle.
  std::array<std::vector<double>, 2> proposal_cost_;
  std::array<std::vector<double>, 2> arm_cost_, arm_log_w_, arm_w_;
  std::vector<int> ancestors_;
  std::array<std::vector<int>, 2> arm_ancestors_;
  // Search scratch: candidate poses and their costs.
  std::vector<Pose> search_pose_;
  std::vector<double> search_shared_;
  std::vector<std::array<double, 2>> search_arm_;
  std::vector<int> search_order_;
  std::vector<char> search_changed_;
  // The next Step's proposals: owned (SetSearchProposals) or the caller's.
  std::vector<Pose> proposals_;
  std::vector<Side> proposal_sides_;
  const std::vector<Pose>* proposal_poses_from_ = nullptr;
  const std::vector<Side>* proposal_sides_from_ = nullptr;
};

// Systematic resampling: `n` ancestor indices for normalised weights `w`,
// with the single uniform offset u0 in [0, 1).
void SystematicResample(const std::vector<double>& w, double u0, int n,
                        std::vector<int>* ancestors);

// Weighted circular mean of one angle (atan2 of weighted sin and cos sums).
double CircularMean(const std::vector<double>& angles,
                    const std::vector<double>& w);

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_PARTICLE_FILTER_H_
