// Accuracy gates: a thresholds file (YAML) bounds any metric of
// docs/metrics.md from above or below, for the whole sequence or one DOF, and
// a suite's file may refine them per scene:
//
//   mae_deg: {max: 5.0}            # global metrics
//   lost_fraction: {max: 0.0}
//   per_dof:
//     r_elbow_flex: {mae_deg: {max: 6}, max_deg: {max: 20}}
//   per_scene:
//     occlusion: {mae_deg: {max: 8}, per_dof: {...}}
//   settings: {pck_3d_mm: 50, pck_2d_px: 10, lost_wrist_mm: 150}
//
// A per_scene bound replaces the global bound of the same metric and kind.
// Unknown metric, DOF or key names are errors. A bound on a metric without a
// value (fps without run.json) fails.
#ifndef QMOCAP_EVAL_THRESHOLDS_H_
#define QMOCAP_EVAL_THRESHOLDS_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "eval/metrics.h"

namespace qmocap::eval {

struct Bound {
  std::optional<double> min;
  std::optional<double> max;
};

// Bounds for one scene: metric name -> bound, globally and per DOF index.
struct ThresholdSet {
  std::map<std::string, Bound> global;
  std::map<int, std::map<std::string, Bound>> per_dof;

  bool empty() const { return global.empty() && per_dof.empty(); }
};

// Metric settings a thresholds file may fix (flags still override them).
struct ThresholdSettings {
  std::optional<double> pck_3d_mm;
  std::optional<double> pck_2d_px;
  std::optional<double> lost_wrist_mm;
};

struct Thresholds {
  std::string file;
  ThresholdSet base;
  std::map<std::string, ThresholdSet> per_scene;
  ThresholdSettings settings;

  // The bounds that apply to `scene`: base, refined by per_scene[scene].
  ThresholdSet ForScene(const std::string& scene) const;
  // Applies `settings` to options.
  void ApplySettings(EvalOptions* options) const;
};

// Throws InputError naming the file, the key and its line.
Thresholds LoadThresholds(const std::string& path);
Thresholds ParseThresholds(const std::string& yaml_text,
                           const std::string& file_name);

// The outcome of one bound.
struct ThresholdCheck {
  std::string scene;  // may be empty
  std::string dof;    // empty for a global metric
  std::string metric;
  bool is_max = true;  // value <= limit; otherwise value >= limit
  double limit = 0.0;
  double value = 0.0;  // NaN when the metric has no value
  bool passed = false;

  // "r_elbow_flex.mae_deg" or "mae_deg".
  std::string Name() const;
  // "r_elbow_flex.mae_deg = 21.3 > max 6 (scene occlusion)".
  std::string Describe() const;
};

// Every bound of `set`, in a stable order (global metrics, then per DOF).
std::vector<ThresholdCheck> CheckThresholds(const Metrics& metrics,
                                            const ThresholdSet& set,
                                            const std::string& scene);

bool AllPassed(const std::vector<ThresholdCheck>& checks);

// A JUnit XML document with one test case per check, grouped in one test suite
// per scene (the suite is named `suite_name` when scene is empty).
std::string JUnitXml(const std::vector<ThresholdCheck>& checks,
                     const std::string& suite_name);

// Formats a metric value for messages and tables: up to 4 significant
// decimals, "n/a" for NaN.
std::string FormatValue(double value);

}  // namespace qmocap::eval

#endif  // QMOCAP_EVAL_THRESHOLDS_H_
