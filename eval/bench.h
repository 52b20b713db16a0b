// qmocap-bench as a library: for every scene of a suite, synthesise (or reuse
// a cached sequence), track and evaluate, then write a suite summary.
// qmocap-synth and qmocap-track run as subprocesses, so the modules stay
// decoupled; their output goes to a log per scene (docs/bench.md).
//
// RESULTS_DIR/
//   summary.json, summary.md, junit.xml
//   scenes/<scene>/synth.log, track.log, track/ (estimate.csv, run.json),
//                  report/ (qmocap-eval's report folder)
//   cache/<scene>-<key>/     sequences, unless --cache-dir says elsewhere
#ifndef QMOCAP_EVAL_BENCH_H_
#define QMOCAP_EVAL_BENCH_H_

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/suite.h"
#include "eval/thresholds.h"

namespace qmocap::eval {

struct BenchOptions {
  std::filesystem::path suite_dir;
  std::filesystem::path results_dir;
  std::filesystem::path cache_dir;  // empty: RESULTS_DIR/cache
  bool quick = false;
  std::vector<std::string> scenes;  // --scene, empty: all
  Shard shard;
  std::optional<int> particles;  // passed to the tracker
  std::optional<int> threads;    // passed to the tracker
  int jobs = 1;                  // scenes run at once
  std::uint64_t seed = 1;        // the tracker's seed
  std::filesystem::path synth;   // executables; empty: next to this one
  std::filesystem::path track;
  std::filesystem::path thresholds;  // empty: the suite's
  bool plots = true;
  bool force = false;
  bool quiet = false;

  // Throws InputError naming the flag.
  void Check() const;
};

struct SceneResult {
  std::string name;
  std::string status;   // "pass", "fail" or "error"
  std::string message;  // for "error": what went wrong
  int frames = 0;
  double mae_deg = 0.0, mpjpe_mm = 0.0, pck3d = 0.0, pck2d = 0.0;
  double lost_fraction = 0.0, fps = 0.0, ms_per_frame = 0.0;  // NaN if unknown
  std::optional<int> particles;
  bool cached = false;  // the sequence came from the cache
  double synth_s = 0.0, track_s = 0.0, eval_s = 0.0;
  std::string report;  // report.md relative to RESULTS_DIR, "" if none
  std::vector<ThresholdCheck> checks;
};

struct BenchSummary {
  std::string suite_dir;
  bool quick = false;
  std::string shard = "0/1";
  std::optional<int> particles;
  std::optional<int> threads;
  std::uint64_t seed = 1;
  std::string synth_version;
  std::string thresholds_file;
  std::vector<SceneResult> scenes;

  // 2 when a scene had an error, else 1 when a threshold failed, else 0.
  int ExitCode() const;
};

// Runs the suite. Throws InputError for bad options or an unusable suite;
// a scene whose synth, track or eval fails becomes an "error" row instead.
BenchSummary RunBench(const BenchOptions& options);

nlohmann::json SummaryJson(const BenchSummary& summary);
// Throws InputError naming `file` when `j` is not a summary.
BenchSummary SummaryFromJson(const nlohmann::json& j, const std::string& file);
std::string SummaryMarkdown(const BenchSummary& summary);
std::string SummaryTable(const BenchSummary& summary);
// summary.json, summary.md and junit.xml in `dir` (atomically).
void WriteSummary(const std::filesystem::path& dir,
                  const BenchSummary& summary);

// Joins the results of shards into `out_dir` (summary and scene folders).
// Throws InputError when a scene appears twice or a folder has no summary.
BenchSummary MergeResults(const std::vector<std::filesystem::path>& dirs,
                          const std::filesystem::path& out_dir, bool force);

}  // namespace qmocap::eval

#endif  // QMOCAP_EVAL_BENCH_H_
