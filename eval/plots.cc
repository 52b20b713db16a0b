#include "eval/plots.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "eval/process.h"
#include "tracker/model/error.h"
#include "tracker/model/output.h"
#include "tracker/model/pose_csv.h"

namespace qmocap::eval {
namespace fs = std::filesystem;
namespace {

constexpr double kDegPerRad = 57.29577951308232;

// 1-based gnuplot columns of errors.csv. Columns are read as expressions
// ($N) so that an empty field breaks the line instead of being bridged.
int GtColumn(int dof) { return 4 + 3 * dof; }
int EstColumn(int dof) { return 5 + 3 * dof; }
int ErrColumn(int dof) { return 6 + 3 * dof; }
int MmColumn(int joint) { return 4 + 3 * kNumDofs + 2 * joint; }
int PxColumn(int joint) { return MmColumn(joint) + 1; }

// A colour per DOF or joint, colour-blind safe (Okabe-Ito) then extras.
const char* Colour(int i) {
  static const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                   "#56B4E9", "#E69F00", "#000000", "#999999"};
  return kColours[i % 8];
}

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

void AppendField(std::string* line, double value) {
  *line += ',';
  if (!std::isnan(value)) *line += FormatDouble(value);
}

// Shaded rectangles behind the frames that are lost.
std::string LostObjects(const Metrics& m) {
  std::string out;
  int object = 1;
  for (std::size_t i = 0; i < m.frames.size(); ++i) {
    if (!m.frames[i].lost) continue;
    std::size_t j = i;
    while (j + 1 < m.frames.size() && m.frames[j + 1].lost) ++j;
    out += "set object " + std::to_string(object++) + " rect from " +
           Num(m.frames[i].frame - 0.5) + ", graph 0 to " +
           Num(m.frames[j].frame + 0.5) +
           ", graph 1 behind fillcolor rgb \"#F6D3D3\" fillstyle solid 1.0 "
           "noborder\n";
    i = j;
  }
  return out;
}

}  // namespace

std::optional<fs::path> FindGnuplot(const std::string& override_path) {
  std::string chosen = override_path;
  if (chosen.empty()) {
    const char* env = std::getenv("QMOCAP_GNUPLOT");
    if (env != nullptr) chosen = env;
  }
  if (!chosen.empty()) {
    if (IsExecutable(chosen)) return fs::path(chosen);
    if (chosen.find('/') == std::string::npos) return FindOnPath(chosen);
    return std::nullopt;
  }
  return FindOnPath("gnuplot");
}

std::string ErrorsCsv(const Metrics& m) {
  std::string out = "frame,present,lost";
  for (int d = 0; d < kNumDofs; ++d) {
    const std::string n(kDofNames[d]);
    out += ",gt_" + n + "_deg,est_" + n + "_deg,err_" + n + "_deg";
  }
  for (int j = 0; j < kNumScoredJoints; ++j) {
    out += "," + ScoredJointName(j) + "_mm," + ScoredJointName(j) + "_px";
  }
  out += '\n';
  for (const FrameErrors& f : m.frames) {
    std::string line = std::to_string(f.frame) + (f.present ? ",1" : ",0") +
                       (f.lost ? ",1" : ",0");
    for (int d = 0; d < kNumDofs; ++d) {
      AppendField(&line, f.gt[d] * kDegPerRad);
      AppendField(&line, f.present ? f.est[d] * kDegPerRad : NAN);
      AppendField(&line, f.error_deg[d]);
    }
    for (int j = 0; j < kNumScoredJoints; ++j) {
      AppendField(&line, f.joint_mm[j]);
      AppendField(&line, f.joint_px[j]);
    }
    out += line + '\n';
  }
  return out;
}

std::string PlotScript(const Metrics& m, const PlotOptions& options) {
  const std::string title = options.title.empty() ? "" : options.title + ": ";
  const int last_frame = m.frames.empty() ? 1 : m.frames.back().frame;
  std::ostringstream gp;
  gp << "# Figures of a qmocap-eval report; run `gnuplot plots.gp` here.\n"
     << "set datafile separator comma\n"
     << "set datafile missing \"\"\n"
     << "set grid lc rgb \"#DDDDDD\"\n"
     << "set border lw 1\n"
     << "set key top right opaque box lc rgb \"#BBBBBB\" samplen 2\n"
     << "set xrange [0:" << last_frame << "]\n"
     << "set offsets 0, 0, graph 0.08, graph 0.08\n";
  const std::string lost = LostObjects(m);
  const bool any_lost = !lost.empty();
  const std::string lost_key =
      any_lost ? ", keyentry with boxes fillcolor rgb \"#F6D3D3\" fillstyle "
                 "solid 1.0 noborder title \"lost\""
               : "";

  // Fig. 1: angles against frame.
  gp << "\nset terminal pngcairo size 1600,1500 noenhanced font \"DejaVu "
        "Sans,12\"\n"
     << "set output \"angles.png\"\n"
     << "set multiplot layout 4,2 columnsfirst margins 0.06,0.98,0.05,0.91 "
        "spacing 0.07,0.075 title "
     << Quoted(title + "joint angles, ground truth and estimate") << " font "
     << "\"DejaVu Sans,15\"\n"
     << lost;
  for (int d = 0; d < kNumDofs; ++d) {
    const std::string name(kDofNames[d]);
    // One legend for the whole figure, under its title.
    gp << (d == 0 ? "set key at screen 0.5, screen 0.955 center top horizontal "
                    "noopaque nobox samplen 3 width 2\n"
                  : "unset key\n");
    gp << "set title " << Quoted(name + (m.dofs[d].tracked ? "" : " (fixed)"))
       << "\nset xlabel \"frame\"\nset ylabel \"angle (deg)\"\n"
       << "plot \"errors.csv\" skip 1 using 1:" << GtColumn(d)
       << " with lines lw 2.5 lc rgb \"#000000\" title \"ground truth\", "
       << "\"\" skip 1 using 1:($" << EstColumn(d)
       << ") with lines lw 1.8 lc rgb \"#D55E00\" title \"estimate\""
       << lost_key << "\n";
  }
  gp << "unset multiplot\nset key default\n"
     << "set key opaque box lc rgb \"#BBBBBB\" samplen 2\n";

  // Fig. 2: errors against frame.
  gp << "\nset terminal pngcairo size 1600,1300 noenhanced font \"DejaVu "
        "Sans,12\"\n"
     << "set output \"errors.png\"\n"
     << "set multiplot layout 3,1 title "
     << Quoted(title + "tracking error against frame")
     << " font \"DejaVu Sans,15\"\n"
     << "set key outside right top vertical\n"
     << "set lmargin at screen 0.07\nset rmargin at screen 0.82\n"
     << "set yrange [0:*]\nset offsets 0, 0, graph 0.08, 0\n";
  gp << "set title \"angle error of the tracked DOFs\"\nset xlabel "
        "\"frame\"\nset ylabel \"|error| (deg)\"\nplot ";
  bool first = true;
  for (int d = 0; d < kNumDofs; ++d) {
    if (!m.dofs[d].tracked) continue;
    gp << (first ? "" : ", ") << "\"errors.csv\" skip 1 using 1:(abs($"
       << ErrColumn(d) << ")) with lines lw 1.5 lc rgb \"" << Colour(d)
       << "\" title " << Quoted(std::string(kDofNames[d]));
    first = false;
  }
  if (first) gp << "keyentry title \"no tracked DOF\"";
  gp << lost_key << "\n";
  for (int panel = 0; panel < 2; ++panel) {
    const bool mm = panel == 0;
    gp << "set title "
       << Quoted(mm ? "3D joint position error" : "2D reprojection error")
       << "\nset ylabel " << Quoted(mm ? "error (mm)" : "error (px)")
       << "\nplot ";
    first = true;
    for (int j = 0; j < kNumScoredJoints; ++j) {
      if (!m.joints[j].tracked) continue;
      gp << (first ? "" : ", ") << "\"errors.csv\" skip 1 using 1:($"
         << (mm ? MmColumn(j) : PxColumn(j)) << ") with lines lw 1.5 lc rgb \""
         << Colour(j) << "\" title " << Quoted(ScoredJointName(j));
      first = false;
    }
    if (first) gp << "keyentry title \"no tracked joint\"";
    if (mm) {
      gp << ", " << Num(options.lost_wrist_mm)
         << " with lines dt 2 lw 1.5 lc rgb \"#B00000\" title "
         << Quoted("lost (wrist > " + Num(options.lost_wrist_mm) + " mm)")
         << ", " << Num(options.pck_3d_mm)
         << " with lines dt 3 lw 1.5 lc rgb \"#555555\" title "
         << Quoted("PCK " + Num(options.pck_3d_mm) + " mm");
    }
    gp << lost_key << "\n";
  }
  gp << "unset multiplot\n";

  // Fig. 3: per-DOF box plot.
  std::vector<int> dofs;
  for (int d = 0; d < kNumDofs; ++d) {
    if (m.dofs[d].tracked) dofs.push_back(d);
  }
  gp << "\nunset object\nunset lmargin\nunset rmargin\nset terminal pngcairo "
        "size 1400,800 noenhanced font "
        "\"DejaVu Sans,12\"\n"
     << "set output \"error_box.png\"\n"
     << "set title " << Quoted(title + "absolute angle error per DOF")
     << " font \"DejaVu Sans,15\"\n"
     << "set key inside top left vertical\n"
     << "set style boxplot outliers pointtype 7 medianlinewidth 2.5\n"
     << "set pointsize 0.5\n"
     << "set style fill solid 0.35 border -1\n"
     << "set boxwidth 0.5\n"
     << "set offsets 0, 0, graph 0.05, 0\n"
     << "set xrange [0.4:" << dofs.size() + 0.6 << "]\n"
     << "set yrange [0:*]\n"
     << "set xlabel \"DOF\"\nset ylabel \"|error| (deg)\"\n"
     << "set xtics rotate by -25 (";
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    gp << (i ? ", " : "") << Quoted(std::string(kDofNames[dofs[i]])) << " "
       << i + 1;
  }
  gp << ")\n$means << EOD\n";
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const double mean = m.dofs[dofs[i]].abs_error_deg.mean;
    gp << i + 1 << "," << (std::isnan(mean) ? std::string("NaN") : Num(mean))
       << "\n";
  }
  gp << "EOD\nplot ";
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    gp << "\"errors.csv\" skip 1 using (" << i + 1 << "):(abs($"
       << ErrColumn(dofs[i]) << ")) with boxplot lc rgb \"" << Colour(dofs[i])
       << "\" notitle, ";
  }
  gp << "$means using 1:2 with points pointtype 9 pointsize 1.8 lc rgb "
        "\"#000000\" title \"mean\", "
     << "keyentry with boxes fillcolor rgb \"#AAAAAA\" title \"quartiles, "
        "median line\", "
     << "keyentry with points pointtype 7 lc rgb \"#555555\" title "
        "\"outliers (whiskers end at 1.5 IQR)\"\n";
  gp << "unset output\n";
  return gp.str();
}

PlotResult WritePlots(const Metrics& metrics, const fs::path& dir,
                      const PlotOptions& options) {
  PlotResult result;
  if (!options.enabled) {
    result.message = "plots skipped (--no-plots)";
    return result;
  }
  const std::optional<fs::path> gnuplot = FindGnuplot(options.gnuplot);
  if (!gnuplot) {
    result.message =
        "plots skipped: gnuplot not found (install gnuplot-nox, or set "
        "QMOCAP_GNUPLOT)";
    return result;
  }
  if (metrics.frames.empty()) {
    result.message = "plots skipped: no frames";
    return result;
  }
  WriteFileAtomic(dir / "plots.gp", PlotScript(metrics, options));
  const fs::path log = dir / "plots.log";
  const ProcessResult run =
      RunProcess({gnuplot->string(), "plots.gp"}, log, log, dir);
  const std::vector<std::string> files = {"angles.png", "errors.png",
                                          "error_box.png"};
  bool all = run.ok();
  for (const std::string& f : files) {
    std::error_code ec;
    all = all && fs::file_size(dir / f, ec) > 0 && !ec;
  }
  if (!all) {
    result.message = "plots skipped: " + gnuplot->string() + " failed (" +
                     run.Describe() + "): " + TailOfFile(log, 3);
    while (!result.message.empty() && result.message.back() == '\n') {
      result.message.pop_back();
    }
    return result;
  }
  std::error_code ec;
  if (fs::file_size(log, ec) == 0) fs::remove(log, ec);
  result.written = true;
  result.files = files;
  result.message = "plots drawn by " + gnuplot->string();
  return result;
}

}  // namespace qmocap::eval
