// Figures of an evaluation, drawn by gnuplot (pngcairo terminal) when it is
// installed: gnuplot is looked up at run time, and without it every number is
// still written and the result says the plots were skipped.
//
//   angles.png     every DOF's angle against frame, ground truth and estimate
//                  overlaid, lost frames shaded (the paper's Fig. 5)
//   errors.png     angle, 3D joint and 2D reprojection error against frame
//   error_box.png  per-DOF box plot of the absolute angle error
//
// The figures read errors.csv (WriteErrorsCsv) from the same folder; the
// gnuplot script is kept there as plots.gp so a figure can be redrawn.
#ifndef QMOCAP_EVAL_PLOTS_H_
#define QMOCAP_EVAL_PLOTS_H_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "eval/metrics.h"

namespace qmocap::eval {

struct PlotOptions {
  bool enabled = true;
  // gnuplot to run; empty: $QMOCAP_GNUPLOT, else `gnuplot` on PATH.
  std::string gnuplot;
  std::string title;  // e.g. the scene name
  double lost_wrist_mm = 150.0;
  double pck_3d_mm = 50.0;
};

struct PlotResult {
  bool written = false;
  std::string message;             // why not, or which gnuplot drew them
  std::vector<std::string> files;  // file names in the folder
};

// The gnuplot executable to use, or nullopt.
std::optional<std::filesystem::path> FindGnuplot(
    const std::string& override_path);

// The per-frame table the plots read: frame, present, lost, then for every DOF
// gt_<dof>_deg, est_<dof>_deg, err_<dof>_deg (signed, wrapped), then for every
// scored joint <joint>_mm and <joint>_px. Empty fields where there is no value.
std::string ErrorsCsv(const Metrics& metrics);

// The gnuplot script drawing the three figures from errors.csv in the current
// folder.
std::string PlotScript(const Metrics& metrics, const PlotOptions& options);

// Writes plots.gp and the PNGs into `dir` (which must hold errors.csv). Does
// not throw when gnuplot is missing or fails: the result says so, and a log of
// gnuplot's messages is left in dir/plots.log.
PlotResult WritePlots(const Metrics& metrics, const std::filesystem::path& dir,
                      const PlotOptions& options);

}  // namespace qmocap::eval

#endif  // QMOCAP_EVAL_PLOTS_H_
