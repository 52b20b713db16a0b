#include "eval/report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "tracker/model/version.h"

namespace qmocap::eval {
namespace {

using nlohmann::json;

json StatsJson(const ErrorStats& s, const std::string& unit) {
  json j;
  j["count"] = s.count;
  j["mean_" + unit] = JsonNumber(s.mean);
  j["rms_" + unit] = JsonNumber(s.rms);
  j["median_" + unit] = JsonNumber(s.median);
  j["p95_" + unit] = JsonNumber(s.p95);
  j["max_" + unit] = JsonNumber(s.max);
  return j;
}

std::string Fixed(double v, int decimals) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

std::string Signed(double v, int decimals) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%+.*f", decimals, v);
  return buf;
}

std::string Pad(const std::string& s, std::size_t width, bool left = false) {
  if (s.size() >= width) return s;
  const std::string pad(width - s.size(), ' ');
  return left ? s + pad : pad + s;
}

std::string RunLine(const Evaluation& e) {
  std::string s;
  if (!e.input.run) return "no run.json";
  const RunInfo& r = *e.input.run;
  s = "tracker " + (r.version.empty() ? std::string("?") : r.version);
  if (r.seed) s += ", seed " + std::to_string(*r.seed);
  if (r.particles) s += ", " + std::to_string(*r.particles) + " particles";
  if (r.threads) s += ", threads " + std::to_string(*r.threads);
  return s;
}

std::string SpeedLine(const Metrics& m) {
  if (!m.fps) return "speed: n/a (no run.json)";
  return "speed: " + Fixed(*m.fps, 2) + " fps, " +
         Fixed(m.ms_per_frame.value_or(NAN), 1) + " ms/frame";
}

}  // namespace

json JsonNumber(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

json ReportJson(const Evaluation& e) {
  const Metrics& m = e.metrics;
  const SequenceInfo& info = e.input.info;
  json j;
  j["qmocap_eval_version"] = kVersion;
  j["scene"] = e.scene;
  j["seed"] = e.seed;
  j["sequence"] = {
      {"dir", e.input.seq_dir.string()},
      {"scene_file", info.scene_file},
      {"frame_count", info.frame_count},
      {"fps", info.fps},
      {"seed", info.seed},
      {"backend", info.backend},
      {"generator_version", info.generator_version},
      {"image_size", {info.camera.width, info.camera.height}},
  };
  json est = {{"dir", e.out_dir_label}};
  if (e.input.run) {
    const RunInfo& r = *e.input.run;
    json run;
    run["version"] = r.version;
    run["seed"] = r.seed ? json(*r.seed) : json(nullptr);
    run["threads"] = r.threads ? json(*r.threads) : json(nullptr);
    run["particles"] = r.particles ? json(*r.particles) : json(nullptr);
    run["fps"] = r.fps ? JsonNumber(*r.fps) : json(nullptr);
    run["ms_per_frame_median"] = r.ms_per_frame_median
                                     ? JsonNumber(*r.ms_per_frame_median)
                                     : json(nullptr);
    run["skipped_frames"] = r.skipped_frames;
    run["config"] = json::parse(r.config_json);
    est["run"] = run;
  } else {
    est["run"] = nullptr;
  }
  j["estimate"] = est;
  j["settings"] = {{"pck_3d_mm", e.options.pck_3d_mm},
                   {"pck_2d_px", e.options.pck_2d_px},
                   {"lost_wrist_mm", e.options.lost_wrist_mm},
                   {"allow_partial", e.options.allow_partial}};
  json metrics;
  for (const MetricSpec& s : GlobalMetricSpecs()) {
    metrics[std::string(s.name)] = JsonNumber(GlobalMetric(m, s.name));
  }
  metrics["frame_count"] = m.frame_count;
  metrics["scored_frames"] = m.scored_frames;
  metrics["tracked_dofs"] = m.tracked_dofs;
  metrics["tracked_joints"] = m.tracked_joints;
  metrics["mean_deg"] = JsonNumber(m.pooled_deg.mean);
  j["metrics"] = metrics;
  json dofs;
  for (int d = 0; d < kNumDofs; ++d) {
    json dj;
    dj["tracked"] = m.dofs[d].tracked;
    for (const MetricSpec& s : DofMetricSpecs()) {
      dj[std::string(s.name)] = JsonNumber(DofMetric(m, d, s.name));
    }
    dj["bias_deg"] = JsonNumber(m.dofs[d].bias_deg);
    dj["count"] = m.dofs[d].abs_error_deg.count;
    dofs[std::string(kDofNames[d])] = dj;
  }
  j["per_dof"] = dofs;
  json joints;
  for (int k = 0; k < kNumScoredJoints; ++k) {
    const JointMetrics& jm = m.joints[k];
    json jj;
    jj["tracked"] = jm.tracked;
    jj["error_3d"] = StatsJson(jm.error_mm, "mm");
    jj["error_2d"] = StatsJson(jm.error_px, "px");
    jj["pck3d"] = JsonNumber(jm.pck_3d);
    jj["pck2d"] = JsonNumber(jm.pck_2d);
    joints[ScoredJointName(k)] = jj;
  }
  j["per_joint"] = joints;
  json lost_frames = json::array();
  json depth_lost_frames = json::array();
  for (const FrameErrors& f : m.frames) {
    if (f.lost) lost_frames.push_back(f.frame);
    if (f.lost_in_depth) depth_lost_frames.push_back(f.frame);
  }
  j["lost_frame_list"] = lost_frames;
  j["depth_lost_frame_list"] = depth_lost_frames;
  json checks = json::array();
  for (const ThresholdCheck& c : e.checks) {
    checks.push_back({{"name", c.Name()},
                      {"scene", c.scene},
                      {"dof", c.dof.empty() ? json(nullptr) : json(c.dof)},
                      {"metric", c.metric},
                      {"bound", c.is_max ? "max" : "min"},
                      {"limit", c.limit},
                      {"value", JsonNumber(c.value)},
                      {"passed", c.passed}});
  }
  j["thresholds"] = {
      {"file",
       e.thresholds_file.empty() ? json(nullptr) : json(e.thresholds_file)},
      {"passed", e.passed},
      {"checks", checks}};
  j["plots"] = {{"written", e.plots.written},
                {"message", e.plots.message},
                {"files", e.plots.files}};
  return j;
}

std::string ReportTable(const Evaluation& e) {
  const Metrics& m = e.metrics;
  std::ostringstream out;
  out << "scene " << (e.scene.empty() ? std::string("?") : e.scene) << ": "
      << m.frame_count << " frames, " << m.scored_frames << " scored; "
      << RunLine(e) << "\n\n";
  out << Pad("DOF", 17, true) << Pad("MAE", 8) << Pad("RMS", 8)
      << Pad("median", 8) << Pad("P95", 8) << Pad("max", 8) << Pad("bias", 8)
      << "  (deg)\n";
  for (int d = 0; d < kNumDofs; ++d) {
    const ErrorStats& s = m.dofs[d].abs_error_deg;
    out << Pad(std::string(kDofNames[d]) + (m.dofs[d].tracked ? "" : "*"), 17,
               true)
        << Pad(Fixed(s.mean, 2), 8) << Pad(Fixed(s.rms, 2), 8)
        << Pad(Fixed(s.median, 2), 8) << Pad(Fixed(s.p95, 2), 8)
        << Pad(Fixed(s.max, 2), 8) << Pad(Signed(m.dofs[d].bias_deg, 2), 8)
        << "\n";
  }
  out << Pad("tracked DOFs", 17, true) << Pad(Fixed(m.mae_deg, 2), 8)
      << Pad(Fixed(m.pooled_deg.rms, 2), 8)
      << Pad(Fixed(m.pooled_deg.median, 2), 8)
      << Pad(Fixed(m.pooled_deg.p95, 2), 8)
      << Pad(Fixed(m.pooled_deg.max, 2), 8) << "\n";
  if (m.tracked_dofs < kNumDofs) out << "(* fixed in the model, not scored)\n";
  out << "\n"
      << Pad("joint", 17, true) << Pad("3D mean", 9) << Pad("3D max", 9)
      << Pad("2D mean", 9) << Pad("PCK3D", 8) << Pad("PCK2D", 8) << "\n";
  for (int k = 0; k < kNumScoredJoints; ++k) {
    const JointMetrics& jm = m.joints[k];
    if (!jm.tracked) continue;
    out << Pad(ScoredJointName(k), 17, true)
        << Pad(Fixed(jm.error_mm.mean, 1), 9)
        << Pad(Fixed(jm.error_mm.max, 1), 9)
        << Pad(Fixed(jm.error_px.mean, 1), 9) << Pad(Fixed(jm.pck_3d, 3), 8)
        << Pad(Fixed(jm.pck_2d, 3), 8) << "\n";
  }
  out << "\nMAE " << Fixed(m.mae_deg, 2) << " deg, MPJPE "
      << Fixed(m.mpjpe_mm, 1) << " mm, reprojection " << Fixed(m.reproj_px, 2)
      << " px, PCK3D@" << FormatValue(e.options.pck_3d_mm) << "mm "
      << Fixed(m.pck_3d, 3) << ", PCK2D@" << FormatValue(e.options.pck_2d_px)
      << "px " << Fixed(m.pck_2d, 3) << "\n";
  out << "lost " << m.lost_frames << "/" << m.frame_count << " frames ("
      << Fixed(m.lost_fraction, 3) << ", wrist > "
      << FormatValue(e.options.lost_wrist_mm) << " mm), longest run "
      << m.longest_lost_run << "; missing " << m.missing_frames << ", skipped "
      << m.skipped_frames << "\n";
  if (m.lost_frames > 0) {
    out << "  of them in depth only (wrists within "
        << FormatValue(e.options.pck_2d_px)
        << " px in the image): " << m.depth_lost_frames << " ("
        << Fixed(100.0 * m.depth_lost_frames / m.lost_frames, 0) << " %)\n";
  }
  out << SpeedLine(m) << "\n";
  if (!e.thresholds_file.empty()) {
    int failed = 0;
    for (const ThresholdCheck& c : e.checks) failed += c.passed ? 0 : 1;
    out << "\nthresholds " << e.thresholds_file << ": " << e.checks.size()
        << " checked, " << failed << " failed"
        << (failed == 0 ? " - PASS" : " - FAIL") << "\n";
    for (const ThresholdCheck& c : e.checks) {
      if (!c.passed) out << "  FAIL " << c.Describe() << "\n";
    }
  }
  return out.str();
}

std::string ReportMarkdown(const Evaluation& e) {
  const Metrics& m = e.metrics;
  const SequenceInfo& info = e.input.info;
  std::ostringstream md;
  md << "# Evaluation: "
     << (e.scene.empty() ? std::string("sequence") : e.scene) << "\n\n";
  md << "- sequence: `" << e.input.seq_dir.string() << "` (" << info.frame_count
     << " frames at " << FormatValue(info.fps) << " Hz, " << info.camera.width
     << "x" << info.camera.height << ", scene `" << info.scene_file
     << "`, seed " << info.seed << ", generator "
     << (info.generator_version.empty() ? "?" : info.generator_version)
     << ")\n";
  md << "- estimate: `" << e.out_dir_label << "`, " << RunLine(e) << "\n";
  md << "- qmocap-eval " << kVersion << "; PCK at "
     << FormatValue(e.options.pck_3d_mm) << " mm and "
     << FormatValue(e.options.pck_2d_px) << " px; a frame is lost when a "
     << "tracked wrist is more than " << FormatValue(e.options.lost_wrist_mm)
     << " mm off\n\n";
  if (!e.thresholds_file.empty()) {
    md << "**Gate: " << (e.passed ? "PASS" : "FAIL") << "** (thresholds `"
       << e.thresholds_file << "`)\n\n";
  }
  md << "## Summary\n\n| metric | value | unit |\n|---|---:|---|\n";
  for (const MetricSpec& s : GlobalMetricSpecs()) {
    md << "| " << s.name << " | " << FormatValue(GlobalMetric(m, s.name))
       << " | " << s.unit << " |\n";
  }
  md << "\n## Angle error per DOF (deg)\n\n"
     << "| DOF | tracked | MAE | RMS | median | P95 | max | bias |\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (int d = 0; d < kNumDofs; ++d) {
    const ErrorStats& s = m.dofs[d].abs_error_deg;
    md << "| " << kDofNames[d] << " | " << (m.dofs[d].tracked ? "yes" : "fixed")
       << " | " << Fixed(s.mean, 2) << " | " << Fixed(s.rms, 2) << " | "
       << Fixed(s.median, 2) << " | " << Fixed(s.p95, 2) << " | "
       << Fixed(s.max, 2) << " | " << Signed(m.dofs[d].bias_deg, 2) << " |\n";
  }
  md << "\n## Joint error\n\n"
     << "| joint | tracked | 3D mean (mm) | 3D P95 (mm) | 3D max (mm) | 2D "
        "mean "
        "(px) | PCK3D | PCK2D |\n|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (int k = 0; k < kNumScoredJoints; ++k) {
    const JointMetrics& jm = m.joints[k];
    md << "| " << ScoredJointName(k) << " | " << (jm.tracked ? "yes" : "no")
       << " | " << Fixed(jm.error_mm.mean, 1) << " | "
       << Fixed(jm.error_mm.p95, 1) << " | " << Fixed(jm.error_mm.max, 1)
       << " | " << Fixed(jm.error_px.mean, 2) << " | " << Fixed(jm.pck_3d, 3)
       << " | " << Fixed(jm.pck_2d, 3) << " |\n";
  }
  if (!e.checks.empty()) {
    md << "\n## Thresholds\n\n| check | value | bound | result |\n"
       << "|---|---:|---|---|\n";
    for (const ThresholdCheck& c : e.checks) {
      md << "| " << c.Name() << " | " << FormatValue(c.value) << " | "
         << (c.is_max ? "max " : "min ") << FormatValue(c.limit) << " | "
         << (c.passed ? "pass" : "**FAIL**") << " |\n";
    }
  }
  md << "\n## Plots\n\n";
  if (e.plots.written) {
    md << "![joint angles](angles.png)\n\n![errors against frame](errors.png)"
          "\n\n![per-DOF error](error_box.png)\n";
  } else {
    md << e.plots.message << "\n";
  }
  return md.str();
}

}  // namespace qmocap::eval
