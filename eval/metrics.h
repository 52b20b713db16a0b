// Accuracy metrics of a pose estimate against the ground truth of a sequence
// (docs/metrics.md gives every formula).
//
// Angle errors wrap: e = atan2(sin(est - gt), cos(est - gt)), reported in
// degrees. Joint errors come from forward kinematics of both angle sets with
// the sequence's model (millimetres) and from their projection through the
// sequence's camera (pixels, pixel-centre convention of camera.h).
// "Tracked" DOFs are those not marked fixed in the model; the joints of an arm
// are tracked when at least one of its DOFs is.
#ifndef QMOCAP_EVAL_METRICS_H_
#define QMOCAP_EVAL_METRICS_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tracker/model/camera.h"
#include "tracker/model/dof.h"
#include "tracker/model/model.h"
#include "tracker/model/pose_csv.h"

namespace qmocap::eval {

struct EvalOptions {
  double pck_3d_mm = 50.0;  // a joint within this distance counts as correct
  double pck_2d_px = 10.0;  // the same in the image
  double lost_wrist_mm =
      150.0;  // a frame is lost when a tracked wrist is further
  // Score an estimate that lacks some frames; they count as lost.
  bool allow_partial = false;

  // Throws InputError naming the field.
  void Check() const;
};

// Summary of a set of non-negative errors. All NaN when count == 0.
struct ErrorStats {
  int count = 0;
  double mean = 0.0;
  double rms = 0.0;
  double median = 0.0;
  double p95 = 0.0;  // 95th percentile, linear interpolation between ranks
  double max = 0.0;
};

// `values` need not be sorted; they are copied.
ErrorStats ComputeStats(std::vector<double> values);
// The p-quantile (0 <= p <= 1) of sorted values, linear interpolation between
// closest ranks (R type 7). Precondition: !sorted.empty().
double Quantile(const std::vector<double>& sorted, double p);

// Wrapped signed difference est - gt in (-pi, pi].
double WrapAngle(double est_minus_gt);

// What qmocap-track records in run.json (COMMON layout); every field optional.
struct RunInfo {
  std::string version;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::optional<int> particles;
  std::optional<double> fps;
  std::optional<double> ms_per_frame_median;
  std::vector<int> skipped_frames;
  std::string config_json = "{}";  // the "config" object, serialised
};

inline constexpr int kNumScoredJoints = 6;  // elbow, wrist, hand tip per arm
// "r_elbow", "r_wrist", "r_hand_tip", "l_elbow", ...
std::string ScoredJointName(int j);
// The kinematics joint index (kJointNames) and arm of scored joint j.
int ScoredJointKinematicsIndex(int j);
Side ScoredJointSide(int j);

struct DofMetrics {
  bool tracked = true;
  ErrorStats abs_error_deg;  // of |wrapped error|
  double bias_deg = 0.0;     // mean signed error
};

struct JointMetrics {
  bool tracked = true;
  ErrorStats error_mm;  // 3D distance
  ErrorStats error_px;  // 2D distance, over frames where both project
  double pck_3d = 0.0;  // fraction of scored frames within pck_3d_mm
  double pck_2d = 0.0;  // fraction of frames with a projectable ground truth
};

// One frame of the ground truth and, when present, its estimate.
struct FrameErrors {
  int frame = 0;
  bool present = false;  // the estimate has this frame
  bool lost = false;
  // Lost, but every tracked wrist within pck_2d_px of the truth in the image:
  // the image is fitted and the depth is wrong.
  bool lost_in_depth = false;
  Pose gt = Pose::Zero();
  Pose est = Pose::Zero();                   // zero when absent
  std::array<double, kNumDofs> error_deg{};  // signed, wrapped; NaN when absent
  std::array<double, kNumScoredJoints> joint_mm{};  // NaN when absent
  std::array<double, kNumScoredJoints> joint_px{};  // NaN when not projectable
};

struct Metrics {
  int frame_count = 0;     // ground-truth frames
  int scored_frames = 0;   // frames present in the estimate
  int missing_frames = 0;  // frame_count - scored_frames
  int skipped_frames = 0;  // listed by run.json's skipped_frames
  int tracked_dofs = 0;
  int tracked_joints = 0;

  std::array<DofMetrics, kNumDofs> dofs;
  // Over tracked DOFs: mean of the per-DOF MAEs, and statistics of the pooled
  // absolute errors of all tracked DOFs and frames.
  double mae_deg = 0.0;
  ErrorStats pooled_deg;

  std::array<JointMetrics, kNumScoredJoints> joints;
  double mpjpe_mm = 0.0;  // mean over tracked joints and scored frames
  double joint_max_mm = 0.0;
  double reproj_px = 0.0;  // mean 2D error over tracked joints
  double pck_3d = 0.0;     // over tracked joints and scored frames
  double pck_2d = 0.0;

  int lost_frames = 0;  // missing frames included
  double lost_fraction = 0.0;
  int longest_lost_run = 0;   // consecutive lost frames
  int depth_lost_frames = 0;  // lost frames with FrameErrors::lost_in_depth

  std::optional<double> fps;
  std::optional<double> ms_per_frame;

  std::vector<FrameErrors> frames;  // one per ground-truth frame
};

// Scores `estimate` against `groundtruth`. The frames of `estimate` must be a
// subset of those of `groundtruth` (see ValidateEstimate). `run` may be null.
Metrics ComputeMetrics(const Model& model, const Camera& camera,
                       const PoseTable& groundtruth, const PoseTable& estimate,
                       const RunInfo* run, const EvalOptions& options);

// Throws InputError (naming `estimate_file`) unless every estimate frame is a
// ground-truth frame and, without allow_partial, every ground-truth frame has
// an estimate.
void ValidateEstimate(const PoseTable& groundtruth, const PoseTable& estimate,
                      const std::string& estimate_file, bool allow_partial);

// The metrics a thresholds file may name (docs/metrics.md). Global metrics
// describe the whole sequence; per-DOF metrics one DOF.
struct MetricSpec {
  std::string_view name;
  std::string_view unit;
  std::string_view description;
};
const std::vector<MetricSpec>& GlobalMetricSpecs();
const std::vector<MetricSpec>& DofMetricSpecs();
bool IsGlobalMetric(std::string_view name);
bool IsDofMetric(std::string_view name);

// The value of a named metric; NaN when it has no value (fps without run.json,
// an empty estimate). Precondition: the name is known (Is*Metric).
double GlobalMetric(const Metrics& metrics, std::string_view name);
double DofMetric(const Metrics& metrics, int dof, std::string_view name);

}  // namespace qmocap::eval

#endif  // QMOCAP_EVAL_METRICS_H_
