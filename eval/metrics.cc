#include "eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"

namespace qmocap::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

double Mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double Fraction(int hits, int total) {
  return total > 0 ? static_cast<double>(hits) / total : kNaN;
}

// An arm's joints are scored when any of its DOFs is tracked.
bool ArmTracked(const Model& model, Side side) {
  for (int d = FirstDof(side); d < FirstDof(side) + kDofsPerArm; ++d) {
    if (!model.fixed[d]) return true;
  }
  return false;
}

}  // namespace

void EvalOptions::Check() const {
  if (!(pck_3d_mm > 0.0) || !std::isfinite(pck_3d_mm)) {
    throw InputError("", "pck_3d_mm", "must be a positive number");
  }
  if (!(pck_2d_px > 0.0) || !std::isfinite(pck_2d_px)) {
    throw InputError("", "pck_2d_px", "must be a positive number");
  }
  if (!(lost_wrist_mm > 0.0) || !std::isfinite(lost_wrist_mm)) {
    throw InputError("", "lost_wrist_mm", "must be a positive number");
  }
}

double Quantile(const std::vector<double>& sorted, double p) {
  const double h = p * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

ErrorStats ComputeStats(std::vector<double> values) {
  ErrorStats s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) {
    s.mean = s.rms = s.median = s.p95 = s.max = kNaN;
    return s;
  }
  std::sort(values.begin(), values.end());
  double sum = 0.0, sum_sq = 0.0;
  for (double x : values) {
    sum += x;
    sum_sq += x * x;
  }
  const auto n = static_cast<double>(values.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sum_sq / n);
  s.median = Quantile(values, 0.5);
  s.p95 = Quantile(values, 0.95);
  s.max = values.back();
  return s;
}

double WrapAngle(double est_minus_gt) {
  return std::atan2(std::sin(est_minus_gt), std::cos(est_minus_gt));
}

std::string ScoredJointName(int j) {
  const std::string side = ScoredJointSide(j) == Side::kRight ? "r_" : "l_";
  return side + std::string(kJointNames[ScoredJointKinematicsIndex(j)]);
}
// Scored joint j: arm j / 3, joint 1 + j % 3 of kJointNames (elbow, wrist,
// hand tip); the shoulder never moves and is not scored.
int ScoredJointKinematicsIndex(int j) { return 1 + j % 3; }
Side ScoredJointSide(int j) { return j < 3 ? Side::kRight : Side::kLeft; }

void ValidateEstimate(const PoseTable& groundtruth, const PoseTable& estimate,
                      const std::string& estimate_file, bool allow_partial) {
  std::map<int, int> gt_index;
  for (std::size_t i = 0; i < groundtruth.frames.size(); ++i) {
    gt_index[groundtruth.frames[i]] = static_cast<int>(i);
  }
  const std::string gt_range =
      groundtruth.frames.empty()
          ? std::string("none")
          : std::to_string(groundtruth.frames.front()) + ".." +
                std::to_string(groundtruth.frames.back());
  for (int f : estimate.frames) {
    if (!gt_index.count(f)) {
      throw InputError(estimate_file, "frame " + std::to_string(f),
                       "not a ground-truth frame (groundtruth.csv has " +
                           std::to_string(groundtruth.frames.size()) +
                           " frames, " + gt_range + ")");
    }
  }
  if (estimate.frames.size() == groundtruth.frames.size()) return;
  // Frames are strictly increasing in both, so the first gap is the first
  // position where they differ.
  int first_missing = groundtruth.frames.back();
  for (std::size_t i = 0; i < groundtruth.frames.size(); ++i) {
    if (i >= estimate.frames.size() ||
        estimate.frames[i] != groundtruth.frames[i]) {
      first_missing = groundtruth.frames[i];
      break;
    }
  }
  const std::size_t missing =
      groundtruth.frames.size() - estimate.frames.size();
  if (!allow_partial) {
    throw InputError(
        estimate_file, "",
        std::to_string(missing) + " of " +
            std::to_string(groundtruth.frames.size()) +
            " ground-truth frames have no estimate (first: frame " +
            std::to_string(first_missing) + ", estimate has " +
            std::to_string(estimate.frames.size()) +
            " rows); pass --allow-partial to score it with the "
            "missing frames counted as lost");
  }
}

Metrics ComputeMetrics(const Model& model, const Camera& camera,
                       const PoseTable& groundtruth, const PoseTable& estimate,
                       const RunInfo* run, const EvalOptions& options) {
  Metrics m;
  m.frame_count = static_cast<int>(groundtruth.frames.size());
  std::map<int, int> est_index;
  for (std::size_t i = 0; i < estimate.frames.size(); ++i) {
    est_index[estimate.frames[i]] = static_cast<int>(i);
  }

  std::array<bool, kNumScoredJoints> joint_tracked{};
  for (int j = 0; j < kNumScoredJoints; ++j) {
    joint_tracked[j] = ArmTracked(model, ScoredJointSide(j));
    m.joints[j].tracked = joint_tracked[j];
    m.tracked_joints += joint_tracked[j] ? 1 : 0;
  }
  for (int d = 0; d < kNumDofs; ++d) {
    m.dofs[d].tracked = !model.fixed[d];
    m.tracked_dofs += m.dofs[d].tracked ? 1 : 0;
  }

  std::array<std::vector<double>, kNumDofs> abs_deg;
  std::array<double, kNumDofs> signed_sum{};
  std::vector<double> pooled_deg;
  std::array<std::vector<double>, kNumScoredJoints> joint_mm, joint_px;
  std::array<int, kNumScoredJoints> hits_3d{}, hits_2d{}, total_2d{};
  std::vector<double> all_mm, all_px;
  int all_hits_3d = 0, all_total_3d = 0, all_hits_2d = 0, all_total_2d = 0;

  Kinematics gt_kin, est_kin;
  m.frames.reserve(groundtruth.frames.size());
  int run_length = 0;
  for (std::size_t i = 0; i < groundtruth.frames.size(); ++i) {
    FrameErrors fe;
    fe.frame = groundtruth.frames[i];
    fe.gt = groundtruth.poses[i];
    fe.error_deg.fill(kNaN);
    fe.joint_mm.fill(kNaN);
    fe.joint_px.fill(kNaN);
    const auto it = est_index.find(fe.frame);
    fe.present = it != est_index.end();
    if (fe.present) {
      ++m.scored_frames;
      fe.est = estimate.poses[it->second];
      for (int d = 0; d < kNumDofs; ++d) {
        const double e = WrapAngle(fe.est[d] - fe.gt[d]) * kDegPerRad;
        fe.error_deg[d] = e;
        abs_deg[d].push_back(std::abs(e));
        signed_sum[d] += e;
        if (!model.fixed[d]) pooled_deg.push_back(std::abs(e));
      }
      ForwardKinematics(model, fe.gt, &gt_kin);
      ForwardKinematics(model, fe.est, &est_kin);
      bool wrists_in_image = true;
      for (int j = 0; j < kNumScoredJoints; ++j) {
        const int side = static_cast<int>(ScoredJointSide(j));
        const int k = ScoredJointKinematicsIndex(j);
        const Eigen::Vector3d& g = JointOf(gt_kin.arms[side], k);
        const Eigen::Vector3d& e = JointOf(est_kin.arms[side], k);
        const double mm = (e - g).norm() * 1000.0;
        fe.joint_mm[j] = mm;
        joint_mm[j].push_back(mm);
        const bool hit_3d = mm <= options.pck_3d_mm;
        hits_3d[j] += hit_3d ? 1 : 0;
        const std::optional<Eigen::Vector2d> g_px = camera.Project(g);
        const std::optional<Eigen::Vector2d> e_px = camera.Project(e);
        bool hit_2d = false;
        if (g_px) {
          ++total_2d[j];
          if (e_px) {
            const double px = (*e_px - *g_px).norm();
            fe.joint_px[j] = px;
            joint_px[j].push_back(px);
            hit_2d = px <= options.pck_2d_px;
            hits_2d[j] += hit_2d ? 1 : 0;
          }
        }
        if (joint_tracked[j]) {
          all_mm.push_back(mm);
          ++all_total_3d;
          all_hits_3d += hit_3d ? 1 : 0;
          if (g_px) {
            ++all_total_2d;
            all_hits_2d += hit_2d ? 1 : 0;
            if (e_px) all_px.push_back(fe.joint_px[j]);
          }
          if (k == 2 && mm > options.lost_wrist_mm) fe.lost = true;
          if (k == 2 && !(g_px && e_px && hit_2d)) wrists_in_image = false;
        }
      }
      fe.lost_in_depth = fe.lost && wrists_in_image;
      m.depth_lost_frames += fe.lost_in_depth ? 1 : 0;
    } else {
      fe.lost = true;
    }
    if (fe.lost) {
      ++m.lost_frames;
      run_length = (i > 0 && m.frames.back().lost) ? run_length + 1 : 1;
      m.longest_lost_run = std::max(m.longest_lost_run, run_length);
    }
    m.frames.push_back(fe);
  }
  m.missing_frames = m.frame_count - m.scored_frames;
  m.lost_fraction = Fraction(m.lost_frames, m.frame_count);

  std::vector<double> tracked_maes;
  for (int d = 0; d < kNumDofs; ++d) {
    m.dofs[d].bias_deg =
        abs_deg[d].empty() ? kNaN : signed_sum[d] / abs_deg[d].size();
    m.dofs[d].abs_error_deg = ComputeStats(std::move(abs_deg[d]));
    if (m.dofs[d].tracked) tracked_maes.push_back(m.dofs[d].abs_error_deg.mean);
  }
  m.mae_deg = m.scored_frames > 0 ? Mean(tracked_maes) : kNaN;
  m.pooled_deg = ComputeStats(std::move(pooled_deg));

  for (int j = 0; j < kNumScoredJoints; ++j) {
    JointMetrics& jm = m.joints[j];
    jm.pck_3d = Fraction(hits_3d[j], static_cast<int>(joint_mm[j].size()));
    jm.pck_2d = Fraction(hits_2d[j], total_2d[j]);
    jm.error_mm = ComputeStats(std::move(joint_mm[j]));
    jm.error_px = ComputeStats(std::move(joint_px[j]));
  }
  m.mpjpe_mm = Mean(all_mm);
  m.joint_max_mm =
      all_mm.empty() ? kNaN : *std::max_element(all_mm.begin(), all_mm.end());
  m.reproj_px = Mean(all_px);
  m.pck_3d = Fraction(all_hits_3d, all_total_3d);
  m.pck_2d = Fraction(all_hits_2d, all_total_2d);

  if (run != nullptr) {
    m.skipped_frames = static_cast<int>(run->skipped_frames.size());
    m.fps = run->fps;
    if (run->ms_per_frame_median) {
      m.ms_per_frame = run->ms_per_frame_median;
    } else if (run->fps && *run->fps > 0.0) {
      m.ms_per_frame = 1000.0 / *run->fps;
    }
  }
  return m;
}

const std::vector<MetricSpec>& GlobalMetricSpecs() {
  static const std::vector<MetricSpec> specs = {
      {"mae_deg", "deg",
       "mean over tracked DOFs of the per-DOF mean absolute error"},
      {"rms_deg", "deg",
       "RMS of the absolute errors of all tracked DOFs and frames"},
      {"median_deg", "deg",
       "median of the absolute errors of all tracked DOFs and frames"},
      {"p95_deg", "deg", "95th percentile of the same pooled absolute errors"},
      {"max_deg", "deg",
       "largest absolute error of any tracked DOF in any frame"},
      {"mpjpe_mm", "mm",
       "mean 3D error of the tracked elbows, wrists and hand tips"},
      {"joint_max_mm", "mm",
       "largest 3D error of a tracked joint in any frame"},
      {"reproj_px", "px", "mean 2D reprojection error of the tracked joints"},
      {"pck3d", "fraction",
       "fraction of tracked joints within pck_3d_mm in 3D"},
      {"pck2d", "fraction",
       "fraction of tracked joints within pck_2d_px in the image"},
      {"lost_frames", "frames",
       "frames whose tracked wrist error exceeds lost_wrist_mm, plus missing "
       "frames"},
      {"lost_fraction", "fraction", "lost_frames / frame count"},
      {"longest_lost_run", "frames", "longest run of consecutive lost frames"},
      {"depth_lost_frames", "frames",
       "lost frames whose tracked wrists are all within pck_2d_px in the "
       "image (the arm fits the image at the wrong depth)"},
      {"missing_frames", "frames",
       "ground-truth frames without an estimate row"},
      {"skipped_frames", "frames",
       "frames run.json lists as skipped by the tracker"},
      {"fps", "frames/s", "tracker speed from run.json"},
      {"ms_per_frame", "ms", "median tracker time per frame from run.json"},
  };
  return specs;
}

const std::vector<MetricSpec>& DofMetricSpecs() {
  static const std::vector<MetricSpec> specs = {
      {"mae_deg", "deg", "mean absolute error"},
      {"rms_deg", "deg", "root mean square error"},
      {"median_deg", "deg", "median absolute error"},
      {"p95_deg", "deg", "95th percentile of the absolute error"},
      {"max_deg", "deg", "largest absolute error"},
  };
  return specs;
}

bool IsGlobalMetric(std::string_view name) {
  for (const MetricSpec& s : GlobalMetricSpecs()) {
    if (s.name == name) return true;
  }
  return false;
}

bool IsDofMetric(std::string_view name) {
  for (const MetricSpec& s : DofMetricSpecs()) {
    if (s.name == name) return true;
  }
  return false;
}

double GlobalMetric(const Metrics& m, std::string_view name) {
  if (name == "mae_deg") return m.mae_deg;
  if (name == "rms_deg") return m.pooled_deg.rms;
  if (name == "median_deg") return m.pooled_deg.median;
  if (name == "p95_deg") return m.pooled_deg.p95;
  if (name == "max_deg") return m.pooled_deg.max;
  if (name == "mpjpe_mm") return m.mpjpe_mm;
  if (name == "joint_max_mm") return m.joint_max_mm;
  if (name == "reproj_px") return m.reproj_px;
  if (name == "pck3d") return m.pck_3d;
  if (name == "pck2d") return m.pck_2d;
  if (name == "lost_frames") return m.lost_frames;
  if (name == "lost_fraction") return m.lost_fraction;
  if (name == "longest_lost_run") return m.longest_lost_run;
  if (name == "depth_lost_frames") return m.depth_lost_frames;
  if (name == "missing_frames") return m.missing_frames;
  if (name == "skipped_frames") return m.skipped_frames;
  if (name == "fps") return m.fps.value_or(kNaN);
  if (name == "ms_per_frame") return m.ms_per_frame.value_or(kNaN);
  return kNaN;
}

double DofMetric(const Metrics& m, int dof, std::string_view name) {
  const ErrorStats& s = m.dofs[dof].abs_error_deg;
  if (name == "mae_deg") return s.mean;
  if (name == "rms_deg") return s.rms;
  if (name == "median_deg") return s.median;
  if (name == "p95_deg") return s.p95;
  if (name == "max_deg") return s.max;
  return kNaN;
}

}  // namespace qmocap::eval
