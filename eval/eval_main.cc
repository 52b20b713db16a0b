// qmocap-eval SEQ_DIR OUT_DIR: scores OUT_DIR/estimate.csv against the ground
// truth of the sequence folder SEQ_DIR, writes a report and checks thresholds.
// Exit 0 when every threshold holds, 1 when one fails, 2 on bad input.
#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>

#include "eval/evaluate.h"
#include "eval/report.h"
#include "tracker/model/error.h"
#include "tracker/model/output.h"
#include "tracker/model/version.h"

namespace {

int Run(int argc, char** argv) {
  using namespace qmocap;
  CLI::App app{
      "Scores a pose estimate (OUT_DIR/estimate.csv, the layout of "
      "groundtruth.csv) against the ground truth of a sequence folder, "
      "writes report.json, report.md and plots, and checks thresholds.\n"
      "Exit codes: 0 all thresholds hold, 1 a threshold failed, 2 bad input.",
      "qmocap-eval"};
  std::string seq_dir, out_dir, thresholds_file, report_dir, junit_file;
  std::string scene, gnuplot;
  bool json = false, force = false, quiet = false, no_plots = false;
  std::optional<double> pck_mm, pck_px, lost_mm;
  eval::EvaluateOptions options;
  app.add_option("SEQ_DIR", seq_dir,
                 "sequence folder (sequence.yaml, groundtruth.csv)")
      ->required();
  app.add_option("OUT_DIR", out_dir,
                 "tracker output folder (estimate.csv, run.json)")
      ->required();
  app.add_option("--thresholds", thresholds_file,
                 "thresholds YAML file (docs/metrics.md)");
  app.add_option("--report", report_dir,
                 "folder for the report files (default OUT_DIR/report)");
  app.add_option("--junit", junit_file,
                 "write a JUnit XML file, one test case per threshold");
  app.add_flag("--json", json,
               "print report.json on stdout instead of the table");
  app.add_flag("--allow-partial", options.metrics.allow_partial,
               "score an estimate that lacks frames; they count as lost");
  app.add_option("--pck-mm", pck_mm, "PCK distance in 3D, mm (default 50)");
  app.add_option("--pck-px", pck_px,
                 "PCK distance in the image, px (default 10)");
  app.add_option("--lost-mm", lost_mm,
                 "wrist error that makes a frame lost, mm (default 150)");
  app.add_option("--scene", scene,
                 "scene name for per_scene thresholds (default: from "
                 "sequence.yaml's scene_file)");
  app.add_flag("--no-plots", no_plots, "do not draw the PNG plots");
  app.add_option(
      "--gnuplot", gnuplot,
      "gnuplot executable (default $QMOCAP_GNUPLOT, else gnuplot on PATH)");
  app.add_flag("--force", force,
               "replace an existing report folder or JUnit file");
  app.add_flag("--quiet", quiet, "print only failing thresholds and errors");
  app.add_option("--seed", options.seed,
                 "recorded in report.json; scoring itself uses no randomness");
  app.set_version_flag("--version", std::string(kVersion));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    eval::Thresholds thresholds;
    if (!thresholds_file.empty()) {
      thresholds = eval::LoadThresholds(thresholds_file);
      options.thresholds = &thresholds;
      thresholds.ApplySettings(&options.metrics);
    }
    if (pck_mm) options.metrics.pck_3d_mm = *pck_mm;
    if (pck_px) options.metrics.pck_2d_px = *pck_px;
    if (lost_mm) options.metrics.lost_wrist_mm = *lost_mm;
    try {
      options.metrics.Check();
    } catch (const InputError& e) {
      const std::string flag = e.field() == "pck_3d_mm"   ? "--pck-mm"
                               : e.field() == "pck_2d_px" ? "--pck-px"
                                                          : "--lost-mm";
      throw InputError("", flag, "must be a positive number");
    }
    if (!junit_file.empty()) CheckOverwrite(junit_file, force);
    options.scene = scene;
    options.report_dir = report_dir;
    options.force = force;
    options.plots.enabled = !no_plots;
    options.plots.gnuplot = gnuplot;

    const eval::Evaluation e = eval::Evaluate(seq_dir, out_dir, options);
    if (!junit_file.empty()) {
      WriteFileAtomic(
          junit_file,
          eval::JUnitXml(e.checks, e.scene.empty() ? "qmocap-eval" : e.scene));
    }
    if (json) {
      std::cout << eval::ReportJson(e).dump(2) << "\n";
    } else if (!quiet) {
      std::cout << eval::ReportTable(e);
      std::cout << "report: " << e.report_dir.string() << "\n";
    }
    if (!e.plots.written && !no_plots)
      std::cerr << "qmocap-eval: " << e.plots.message << "\n";
    if (!e.passed) {
      if (quiet || json) {
        for (const eval::ThresholdCheck& c : e.checks) {
          if (!c.passed)
            std::cerr << "qmocap-eval: FAIL " << c.Describe() << "\n";
        }
      }
      return kExitGateFailed;
    }
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << "qmocap-eval: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    // Filesystem and parser errors from the standard library: still bad input.
    std::cerr << "qmocap-eval: error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
