// qmocap-bench SUITE_DIR -o RESULTS_DIR: synthesises, tracks and evaluates
// every scene of a suite and writes summary.md / summary.json.
// qmocap-bench merge RESULTS_DIR... -o MERGED_DIR joins shard results.
// Exit 0 when every scene passes its thresholds, 1 when one fails, 2 on bad
// input or when a scene could not be run.
#include <CLI/CLI.hpp>
#include <cstring>
#include <iostream>
#include <optional>

#include "eval/bench.h"
#include "tracker/model/error.h"
#include "tracker/model/version.h"

namespace {

using namespace qmocap;

int Merge(int argc, char** argv) {
  CLI::App app{
      "Joins the results of qmocap-bench shards (--shard K/N) into one "
      "summary.",
      "qmocap-bench merge"};
  std::vector<std::string> inputs;
  std::string out;
  bool force = false, quiet = false;
  std::uint64_t seed = 0;
  app.add_option("RESULTS_DIR", inputs, "results folders of the shards")
      ->required();
  app.add_option("-o,--output", out, "merged results folder")->required();
  app.add_flag("--force", force, "replace existing merged results");
  app.add_flag("--quiet", quiet, "print only failures");
  app.add_option("--seed", seed,
                 "accepted for uniformity; merging is deterministic");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  std::vector<std::filesystem::path> dirs(inputs.begin(), inputs.end());
  const eval::BenchSummary s = eval::MergeResults(dirs, out, force);
  if (!quiet) std::cout << eval::SummaryTable(s);
  return s.ExitCode();
}

int Bench(int argc, char** argv) {
  CLI::App app{
      "Runs a benchmark suite: for each scene, qmocap-synth (reusing a cached "
      "sequence), qmocap-track and the evaluation against the suite's "
      "thresholds; writes RESULTS_DIR/summary.md and summary.json.\n"
      "`qmocap-bench merge DIR... -o OUT` joins shard results.\n"
      "Exit codes: 0 all pass, 1 a threshold failed, 2 bad input or a scene "
      "could not be run.",
      "qmocap-bench"};
  eval::BenchOptions o;
  std::string suite, results, cache, synth, track, thresholds, shard = "0/1";
  std::optional<int> particles, threads;
  bool no_plots = false;
  app.add_option("SUITE_DIR", suite,
                 "suite folder (scene YAML files, quick.yaml, "
                 "thresholds.yaml)")
      ->required();
  app.add_option("-o,--output", results, "results folder")->required();
  app.add_flag("--quick", o.quick,
               "the reduced CI suite defined by SUITE_DIR/quick.yaml");
  app.add_option("--scene", o.scenes, "run only this scene (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--shard", shard,
                 "run every N-th scene starting at K (0 <= K < N)");
  app.add_option("--particles", particles, "particles for qmocap-track");
  app.add_option("--threads", threads, "threads for qmocap-track");
  app.add_option("--jobs", o.jobs, "scenes run at the same time (default 1)");
  app.add_option("--seed", o.seed, "seed for qmocap-track (default 1)");
  app.add_option("--synth", synth,
                 "qmocap-synth executable (default $QMOCAP_SYNTH, else next to "
                 "qmocap-bench)");
  app.add_option("--track", track,
                 "qmocap-track executable (default $QMOCAP_TRACK, else next to "
                 "qmocap-bench)");
  app.add_option("--thresholds", thresholds,
                 "thresholds file (default: quick.yaml's, else "
                 "SUITE_DIR/thresholds.yaml)");
  app.add_option("--cache-dir", cache,
                 "sequence cache (default RESULTS_DIR/cache)");
  app.add_flag("--no-plots", no_plots, "do not draw the per-scene plots");
  app.add_flag("--force", o.force, "replace existing results");
  app.add_flag("--quiet", o.quiet, "no progress, print only failures");
  app.set_version_flag("--version", std::string(kVersion));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  o.suite_dir = suite;
  o.results_dir = results;
  o.cache_dir = cache;
  o.synth = synth;
  o.track = track;
  o.thresholds = thresholds;
  o.particles = particles;
  o.threads = threads;
  o.plots = !no_plots;
  o.shard = eval::ParseShard(shard);
  const eval::BenchSummary s = eval::RunBench(o);
  const std::string table = eval::SummaryTable(s);
  if (!o.quiet) {
    std::cout << table << "summary: " << (o.results_dir / "summary.md").string()
              << "\n";
  } else if (s.ExitCode() != kExitOk) {
    std::cerr << table;
  }
  return s.ExitCode();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc > 1 && std::strcmp(argv[1], "merge") == 0) {
      return Merge(argc - 1, argv + 1);
    }
    return Bench(argc, argv);
  } catch (const InputError& e) {
    std::cerr << "qmocap-bench: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "qmocap-bench: error: " << e.what() << "\n";
    return kExitBadInput;
  }
}
