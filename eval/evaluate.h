// qmocap-eval as a library call: load a sequence and a tracker output, score
// the estimate, check it against thresholds and write the report folder
// (report.json, report.md, errors.csv, plots). qmocap-bench calls this for
// every scene.
#ifndef QMOCAP_EVAL_EVALUATE_H_
#define QMOCAP_EVAL_EVALUATE_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "eval/input.h"
#include "eval/metrics.h"
#include "eval/plots.h"
#include "eval/thresholds.h"

namespace qmocap::eval {

struct EvaluateOptions {
  EvalOptions metrics;
  // Bounds to check; null checks none. The scene's per_scene entry applies.
  const Thresholds* thresholds = nullptr;
  // The scene name for per_scene bounds and titles; empty: from sequence.yaml.
  std::string scene;
  // Where the report goes; empty: OUT_DIR/report. Empty `write_report` skips
  // it.
  std::filesystem::path report_dir;
  bool write_report = true;
  bool force = false;      // replace an existing report folder
  PlotOptions plots;       // title and thresholds are filled in by Evaluate
  std::uint64_t seed = 0;  // recorded only: scoring uses no randomness
  // How the report names OUT_DIR; empty: as given. qmocap-bench tracks into a
  // staging folder that is renamed afterwards, and names the final one here.
  std::string out_dir_label;

  // Throws InputError naming the field.
  void Check() const;
};

struct Evaluation {
  EvalInput input;
  EvalOptions options;
  std::string scene;
  std::string thresholds_file;  // "" when none
  Metrics metrics;
  std::vector<ThresholdCheck> checks;
  bool passed = true;
  PlotResult plots;
  std::filesystem::path report_dir;  // final location, "" when not written
  std::uint64_t seed = 0;
  std::string out_dir_label;  // OUT_DIR as the report names it
};

// Throws InputError on bad input (exit 2 in the command).
Evaluation Evaluate(const std::filesystem::path& seq_dir,
                    const std::filesystem::path& out_dir,
                    const EvaluateOptions& options);

}  // namespace qmocap::eval

#endif  // QMOCAP_EVAL_EVALUATE_H_
