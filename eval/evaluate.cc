#include "eval/evaluate.h"

#include "eval/report.h"
#include "tracker/model/error.h"
#include "tracker/model/output.h"

namespace qmocap::eval {
namespace fs = std::filesystem;

void EvaluateOptions::Check() const { metrics.Check(); }

Evaluation Evaluate(const fs::path& seq_dir, const fs::path& out_dir,
                    const EvaluateOptions& options) {
  options.Check();
  Evaluation e;
  e.options = options.metrics;
  e.seed = options.seed;
  e.out_dir_label =
      options.out_dir_label.empty() ? out_dir.string() : options.out_dir_label;
  e.input = LoadEvalInput(seq_dir, out_dir, options.metrics.allow_partial);
  e.scene = options.scene.empty() ? e.input.scene : options.scene;
  e.metrics = ComputeMetrics(e.input.info.model, e.input.info.camera,
                             e.input.groundtruth, e.input.estimate,
                             e.input.run ? &*e.input.run : nullptr, e.options);
  if (options.thresholds != nullptr) {
    e.thresholds_file = options.thresholds->file;
    e.checks = CheckThresholds(e.metrics, options.thresholds->ForScene(e.scene),
                               e.scene);
    e.passed = AllPassed(e.checks);
  }
  if (!options.write_report) {
    e.plots.message = "no report written";
    return e;
  }

  const fs::path report_dir =
      options.report_dir.empty() ? out_dir / "report" : options.report_dir;
  StagedDir staged(report_dir, options.force);
  WriteFileAtomic(staged.path() / "errors.csv", ErrorsCsv(e.metrics));
  PlotOptions plot_options = options.plots;
  if (plot_options.title.empty()) plot_options.title = e.scene;
  plot_options.lost_wrist_mm = e.options.lost_wrist_mm;
  plot_options.pck_3d_mm = e.options.pck_3d_mm;
  e.plots = WritePlots(e.metrics, staged.path(), plot_options);
  e.report_dir = report_dir;
  WriteFileAtomic(staged.path() / "report.json", ReportJson(e).dump(2) + "\n");
  WriteFileAtomic(staged.path() / "report.md", ReportMarkdown(e));
  staged.Commit();
  return e;
}

}  // namespace qmocap::eval
