#include "eval/bench.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <thread>

#include "eval/evaluate.h"
#include "eval/process.h"
#include "eval/report.h"
#include "tracker/model/error.h"
#include "tracker/model/output.h"
#include "tracker/model/progress.h"
#include "tracker/model/threads.h"
#include "tracker/model/version.h"

namespace qmocap::eval {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kLogLinesShown = 25;

fs::path ResolveTool(const fs::path& flag, const char* env_var,
                     const std::string& name, const std::string& flag_name) {
  fs::path chosen = flag;
  std::string origin = flag_name;
  if (chosen.empty()) {
    if (const char* env = std::getenv(env_var); env != nullptr && *env) {
      chosen = env;
      origin = std::string("$") + env_var;
    }
  }
  if (chosen.empty()) {
    chosen = SelfExecutableDir() / name;
    origin = "the folder of qmocap-bench";
  }
  if (!IsExecutable(chosen)) {
    throw InputError("", flag_name,
                     name + " not found or not executable at " +
                         chosen.string() + " (from " + origin +
                         "); build it or pass " + flag_name + " PATH");
  }
  return fs::absolute(chosen);
}

std::string Trim(std::string s) {
  while (!s.empty() &&
         (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) {
    s.pop_back();
  }
  const std::size_t nl = s.find('\n');
  if (nl != std::string::npos) s = s.substr(0, nl);
  return s;
}

// What `synth --version` prints; without a version flag, a hash of the binary
// so that a rebuilt generator never reuses old sequences.
std::string GeneratorVersion(const fs::path& synth,
                             const fs::path& scratch_dir) {
  const fs::path out =
      scratch_dir / (".synth-version." + std::to_string(getpid()));
  std::error_code ec;
  fs::remove(out, ec);
  const ProcessResult r =
      RunProcess({synth.string(), "--version"}, out, "/dev/null");
  std::string version;
  if (r.ok()) version = Trim(ReadFileBytes(out));
  fs::remove(out, ec);
  if (!version.empty()) return version;
  return "binary-" + HashHex(ReadFileBytes(synth));
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

json CheckJson(const ThresholdCheck& c) {
  return {{"name", c.Name()},
          {"scene", c.scene},
          {"dof", c.dof},
          {"metric", c.metric},
          {"bound", c.is_max ? "max" : "min"},
          {"limit", c.limit},
          {"value", JsonNumber(c.value)},
          {"passed", c.passed}};
}

double NumberOr(const json& j, const char* key, double fallback) {
  if (!j.contains(key) || !j[key].is_number()) return fallback;
  return j[key].get<double>();
}

std::string Fixed(double v, int decimals) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

std::string Pad(const std::string& s, std::size_t width, bool left = false) {
  if (s.size() >= width) return s;
  const std::string pad(width - s.size(), ' ');
  return left ? s + pad : pad + s;
}

struct Context {
  const BenchOptions* options;
  fs::path synth, track;
  std::string synth_version;
  fs::path cache_dir;
  fs::path scenes_dir;  // staging folder of RESULTS_DIR/scenes
  std::optional<int> frames, width, height;
  std::optional<int> particles;
  const Thresholds* thresholds;  // may be null
  std::mutex* print_mutex;
};

void FailScene(SceneResult* r, const Context& ctx, const std::string& what,
               const fs::path& log) {
  r->status = "error";
  r->message = what;
  const std::lock_guard<std::mutex> lock(*ctx.print_mutex);
  std::cerr << "\nqmocap-bench: scene " << r->name << ": " << what << "\n";
  if (!log.empty()) {
    const std::string tail = TailOfFile(log, kLogLinesShown);
    std::cerr << "---- last lines of " << log.filename().string() << " ----\n"
              << (tail.empty() ? "(empty)\n" : tail) << "----\n";
  }
}

SceneResult RunScene(const SceneEntry& scene, const Context& ctx) {
  const BenchOptions& o = *ctx.options;
  SceneResult r;
  r.name = scene.name;
  r.particles = ctx.particles;
  r.mae_deg = r.mpjpe_mm = r.pck3d = r.pck2d = r.lost_fraction = r.fps =
      r.ms_per_frame = kNaN;
  const fs::path dir = ctx.scenes_dir / scene.name;
  std::string stage = "synth";  // for messages
  try {
    fs::create_directories(dir);
    // 1. The sequence, from the cache when scene and generator are unchanged.
    const std::string key =
        SequenceCacheKey(ReadFileBytes(scene.file), ctx.synth_version,
                         ctx.frames, ctx.width, ctx.height);
    const fs::path seq = ctx.cache_dir / (scene.name + "-" + key);
    const fs::path synth_log = dir / "synth.log";
    auto start = std::chrono::steady_clock::now();
    if (fs::exists(seq / "sequence.yaml")) {
      r.cached = true;
      WriteFileAtomic(synth_log, "cached sequence " + seq.string() + "\n");
    } else {
      std::vector<std::string> argv = {ctx.synth.string(), scene.file.string(),
                                       "-o", seq.string()};
      if (ctx.frames)
        argv.insert(argv.end(), {"--frames", std::to_string(*ctx.frames)});
      if (ctx.width) {
        argv.insert(argv.end(), {"--size", std::to_string(*ctx.width) + "x" +
                                               std::to_string(*ctx.height)});
      }
      WriteFileAtomic(synth_log, "$ " + ShellQuote(argv) + "\n");
      const ProcessResult p = RunProcess(argv, synth_log, synth_log);
      if (!p.ok() || !fs::exists(seq / "sequence.yaml")) {
        FailScene(&r, ctx,
                  "qmocap-synth failed (" + p.Describe() + "); log: scenes/" +
                      scene.name + "/synth.log",
                  synth_log);
        return r;
      }
    }
    r.synth_s = Seconds(start);

    // 2. Track.
    stage = "track";
    const fs::path track_dir = dir / "track";
    const fs::path track_log = dir / "track.log";
    std::vector<std::string> argv = {
        ctx.track.string(),    seq.string(), "-o",
        track_dir.string(),    "--force",    "--seed",
        std::to_string(o.seed)};
    if (ctx.particles) {
      argv.insert(argv.end(), {"--particles", std::to_string(*ctx.particles)});
    }
    if (o.threads) {
      argv.insert(argv.end(), {"--threads", std::to_string(*o.threads)});
    } else if (o.jobs > 1) {
      // The tracker takes every hardware thread by default; scenes run side
      // by side share them.
      argv.insert(argv.end(),
                  {"--threads",
                   std::to_string(std::max(1, HardwareThreads() / o.jobs))});
    }
    WriteFileAtomic(track_log, "$ " + ShellQuote(argv) + "\n");
    start = std::chrono::steady_clock::now();
    const ProcessResult p = RunProcess(argv, track_log, track_log);
    r.track_s = Seconds(start);
    if (!p.ok()) {
      FailScene(&r, ctx,
                "qmocap-track failed (" + p.Describe() + "); log: scenes/" +
                    scene.name + "/track.log",
                track_log);
      return r;
    }

    // 3. Evaluate.
    stage = "evaluation";
    start = std::chrono::steady_clock::now();
    EvaluateOptions eo;
    if (ctx.thresholds != nullptr) ctx.thresholds->ApplySettings(&eo.metrics);
    eo.thresholds = ctx.thresholds;
    eo.scene = scene.name;
    eo.report_dir = dir / "report";
    eo.force = true;
    eo.plots.enabled = o.plots;
    eo.seed = o.seed;
    eo.out_dir_label =
        (o.results_dir / "scenes" / scene.name / "track").string();
    const Evaluation e = Evaluate(seq, track_dir, eo);
    r.eval_s = Seconds(start);
    const Metrics& m = e.metrics;
    r.frames = m.frame_count;
    r.mae_deg = m.mae_deg;
    r.mpjpe_mm = m.mpjpe_mm;
    r.pck3d = m.pck_3d;
    r.pck2d = m.pck_2d;
    r.lost_fraction = m.lost_fraction;
    r.fps = m.fps.value_or(kNaN);
    r.ms_per_frame = m.ms_per_frame.value_or(kNaN);
    if (e.input.run && e.input.run->particles)
      r.particles = e.input.run->particles;
    r.checks = e.checks;
    r.status = e.passed ? "pass" : "fail";
    r.report = "scenes/" + scene.name + "/report/report.md";
    if (!e.plots.written && o.plots) r.message = e.plots.message;
  } catch (const std::exception& e) {
    FailScene(&r, ctx, stage + " failed: " + e.what(), {});
  }
  return r;
}

}  // namespace

void BenchOptions::Check() const {
  if (jobs < 1) throw InputError("", "--jobs", "must be >= 1");
  if (particles && *particles < 1)
    throw InputError("", "--particles", "must be >= 1");
  if (threads && *threads < 1)
    throw InputError("", "--threads", "must be >= 1");
  if (results_dir.empty())
    throw InputError("", "-o", "RESULTS_DIR is required");
}

int BenchSummary::ExitCode() const {
  bool failed = false;
  for (const SceneResult& s : scenes) {
    if (s.status == "error") return kExitBadInput;
    failed = failed || s.status != "pass";
  }
  return failed ? kExitGateFailed : kExitOk;
}

BenchSummary RunBench(const BenchOptions& o) {
  o.Check();
  const Suite suite = LoadSuite(o.suite_dir);
  const std::vector<SceneEntry> scenes =
      SelectScenes(suite, o.quick, o.scenes, o.shard);

  Context ctx;
  ctx.options = &o;
  ctx.synth = ResolveTool(o.synth, "QMOCAP_SYNTH", "qmocap-synth", "--synth");
  ctx.track = ResolveTool(o.track, "QMOCAP_TRACK", "qmocap-track", "--track");
  if (o.quick) {
    ctx.frames = suite.quick->frames;
    ctx.width = suite.quick->width;
    ctx.height = suite.quick->height;
    ctx.particles = suite.quick->particles;
  }
  if (o.particles) ctx.particles = o.particles;

  fs::path thresholds_file = o.thresholds;
  if (thresholds_file.empty() && o.quick && !suite.quick->thresholds.empty()) {
    thresholds_file = suite.quick->thresholds;
  }
  if (thresholds_file.empty()) thresholds_file = suite.thresholds;
  Thresholds thresholds;
  if (!thresholds_file.empty()) {
    thresholds = LoadThresholds(thresholds_file.string());
    for (const auto& [name, set] : thresholds.per_scene) {
      const bool known =
          std::any_of(suite.scenes.begin(), suite.scenes.end(),
                      [&](const SceneEntry& e) { return e.name == name; });
      if (!known) {
        throw InputError(thresholds_file.string(), "per_scene." + name,
                         "not a scene of " + suite.dir.string());
      }
    }
    ctx.thresholds = &thresholds;
  } else {
    ctx.thresholds = nullptr;
  }

  // Results: refuse to overwrite without --force, before any work.
  if (!o.force && fs::exists(o.results_dir / "summary.json")) {
    throw InputError(o.results_dir.string(), "",
                     "already holds results (summary.json); pass --force to "
                     "replace them");
  }
  fs::create_directories(o.results_dir);
  ctx.cache_dir = o.cache_dir.empty() ? o.results_dir / "cache" : o.cache_dir;
  fs::create_directories(ctx.cache_dir);
  ctx.synth_version = GeneratorVersion(ctx.synth, ctx.cache_dir);
  StagedDir staged(o.results_dir / "scenes", o.force);
  ctx.scenes_dir = staged.path();
  std::mutex print_mutex;
  ctx.print_mutex = &print_mutex;

  BenchSummary summary;
  summary.suite_dir = o.suite_dir.string();
  summary.quick = o.quick;
  summary.shard = o.shard.ToString();
  summary.particles = ctx.particles;
  summary.threads = o.threads;
  summary.seed = o.seed;
  summary.synth_version = ctx.synth_version;
  summary.thresholds_file = thresholds_file.string();
  summary.scenes.resize(scenes.size());

  Progress progress("bench", static_cast<int>(scenes.size()), o.quiet);
  std::atomic<int> next{0};
  int done = 0;
  auto worker = [&]() {
    for (int i = next++; i < static_cast<int>(scenes.size()); i = next++) {
      SceneResult r = RunScene(scenes[i], ctx);
      const std::lock_guard<std::mutex> lock(print_mutex);
      progress.Update(++done, r.name + " " + r.status);
      summary.scenes[i] = std::move(r);
    }
  };
  const int jobs = std::min<int>(o.jobs, std::max<int>(1, scenes.size()));
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  progress.Finish();

  staged.Commit();
  WriteSummary(o.results_dir, summary);
  return summary;
}

json SummaryJson(const BenchSummary& s) {
  json scenes = json::array();
  for (const SceneResult& r : s.scenes) {
    json checks = json::array();
    for (const ThresholdCheck& c : r.checks) checks.push_back(CheckJson(c));
    json failures = json::array();
    for (const ThresholdCheck& c : r.checks) {
      if (!c.passed) failures.push_back(c.Describe());
    }
    scenes.push_back({
        {"name", r.name},
        {"status", r.status},
        {"message", r.message},
        {"frames", r.frames},
        {"particles", r.particles ? json(*r.particles) : json(nullptr)},
        {"mae_deg", JsonNumber(r.mae_deg)},
        {"mpjpe_mm", JsonNumber(r.mpjpe_mm)},
        {"pck3d", JsonNumber(r.pck3d)},
        {"pck2d", JsonNumber(r.pck2d)},
        {"lost_fraction", JsonNumber(r.lost_fraction)},
        {"fps", JsonNumber(r.fps)},
        {"ms_per_frame", JsonNumber(r.ms_per_frame)},
        {"cached_sequence", r.cached},
        {"seconds",
         {{"synth", r.synth_s}, {"track", r.track_s}, {"eval", r.eval_s}}},
        {"report", r.report},
        {"failures", failures},
        {"checks", checks},
    });
  }
  return {{"qmocap_bench_version", kVersion},
          {"suite_dir", s.suite_dir},
          {"quick", s.quick},
          {"shard", s.shard},
          {"particles", s.particles ? json(*s.particles) : json(nullptr)},
          {"threads", s.threads ? json(*s.threads) : json(nullptr)},
          {"seed", s.seed},
          {"synth_version", s.synth_version},
          {"thresholds_file", s.thresholds_file},
          {"exit_code", s.ExitCode()},
          {"passed", s.ExitCode() == kExitOk},
          {"scenes", scenes}};
}

BenchSummary SummaryFromJson(const json& j, const std::string& file) {
  BenchSummary s;
  try {
    s.suite_dir = j.at("suite_dir").get<std::string>();
    s.quick = j.at("quick").get<bool>();
    s.shard = j.at("shard").get<std::string>();
    if (j.at("particles").is_number()) s.particles = j["particles"].get<int>();
    if (j.at("threads").is_number()) s.threads = j["threads"].get<int>();
    s.seed = j.at("seed").get<std::uint64_t>();
    s.synth_version = j.at("synth_version").get<std::string>();
    s.thresholds_file = j.at("thresholds_file").get<std::string>();
    for (const json& r : j.at("scenes")) {
      SceneResult sr;
      sr.name = r.at("name").get<std::string>();
      sr.status = r.at("status").get<std::string>();
      sr.message = r.at("message").get<std::string>();
      sr.frames = r.at("frames").get<int>();
      if (r.at("particles").is_number())
        sr.particles = r["particles"].get<int>();
      sr.mae_deg = NumberOr(r, "mae_deg", kNaN);
      sr.mpjpe_mm = NumberOr(r, "mpjpe_mm", kNaN);
      sr.pck3d = NumberOr(r, "pck3d", kNaN);
      sr.pck2d = NumberOr(r, "pck2d", kNaN);
      sr.lost_fraction = NumberOr(r, "lost_fraction", kNaN);
      sr.fps = NumberOr(r, "fps", kNaN);
      sr.ms_per_frame = NumberOr(r, "ms_per_frame", kNaN);
      sr.cached = r.at("cached_sequence").get<bool>();
      sr.synth_s = NumberOr(r.at("seconds"), "synth", 0.0);
      sr.track_s = NumberOr(r.at("seconds"), "track", 0.0);
      sr.eval_s = NumberOr(r.at("seconds"), "eval", 0.0);
      sr.report = r.at("report").get<std::string>();
      for (const json& c : r.at("checks")) {
        ThresholdCheck tc;
        tc.scene = c.at("scene").get<std::string>();
        tc.dof = c.at("dof").get<std::string>();
        tc.metric = c.at("metric").get<std::string>();
        tc.is_max = c.at("bound").get<std::string>() == "max";
        tc.limit = c.at("limit").get<double>();
        tc.value = NumberOr(c, "value", kNaN);
        tc.passed = c.at("passed").get<bool>();
        sr.checks.push_back(tc);
      }
      s.scenes.push_back(sr);
    }
  } catch (const json::exception& e) {
    throw InputError(file, "",
                     std::string("not a qmocap-bench summary: ") + e.what());
  }
  return s;
}

std::string SummaryTable(const BenchSummary& s) {
  std::ostringstream out;
  out << Pad("scene", 22, true) << Pad("frames", 7) << Pad("MAE(deg)", 10)
      << Pad("MPJPE(mm)", 11) << Pad("PCK3D", 7) << Pad("PCK2D", 7)
      << Pad("lost", 7) << Pad("fps", 7) << "  result\n";
  for (const SceneResult& r : s.scenes) {
    out << Pad(r.name, 22, true) << Pad(std::to_string(r.frames), 7)
        << Pad(Fixed(r.mae_deg, 2), 10) << Pad(Fixed(r.mpjpe_mm, 1), 11)
        << Pad(Fixed(r.pck3d, 3), 7) << Pad(Fixed(r.pck2d, 3), 7)
        << Pad(Fixed(r.lost_fraction, 3), 7) << Pad(Fixed(r.fps, 2), 7) << "  "
        << (r.status == "pass"   ? "PASS"
            : r.status == "fail" ? "FAIL"
                                 : "ERROR")
        << "\n";
  }
  int passed = 0;
  for (const SceneResult& r : s.scenes) passed += r.status == "pass" ? 1 : 0;
  out << passed << "/" << s.scenes.size() << " scenes pass";
  if (s.particles) out << " (" << *s.particles << " particles)";
  out << "\n";
  for (const SceneResult& r : s.scenes) {
    for (const ThresholdCheck& c : r.checks) {
      if (!c.passed) out << "  FAIL " << c.Describe() << "\n";
    }
    if (r.status == "error")
      out << "  ERROR " << r.name << ": " << r.message << "\n";
  }
  return out.str();
}

std::string SummaryMarkdown(const BenchSummary& s) {
  std::ostringstream md;
  md << "# Benchmark summary\n\n"
     << "- suite: `" << s.suite_dir << "`" << (s.quick ? " (quick)" : "")
     << ", shard " << s.shard << "\n"
     << "- tracker: "
     << (s.particles ? std::to_string(*s.particles) : std::string("default"))
     << " particles, "
     << (s.threads ? std::to_string(*s.threads) : std::string("default"))
     << " threads, seed " << s.seed << "\n"
     << "- generator: " << s.synth_version << "\n"
     << "- thresholds: "
     << (s.thresholds_file.empty() ? std::string("none")
                                   : "`" + s.thresholds_file + "`")
     << "\n- qmocap-bench " << kVersion << "\n\n"
     << "| scene | frames | MAE (deg) | MPJPE (mm) | PCK3D | PCK2D | lost | "
        "fps "
        "| result |\n|---|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const SceneResult& r : s.scenes) {
    const std::string name =
        r.report.empty() ? r.name : "[" + r.name + "](" + r.report + ")";
    md << "| " << name << " | " << r.frames << " | " << Fixed(r.mae_deg, 2)
       << " | " << Fixed(r.mpjpe_mm, 1) << " | " << Fixed(r.pck3d, 3) << " | "
       << Fixed(r.pck2d, 3) << " | " << Fixed(r.lost_fraction, 3) << " | "
       << Fixed(r.fps, 2) << " | "
       << (r.status == "pass"   ? "pass"
           : r.status == "fail" ? "**FAIL**"
                                : "**ERROR**")
       << " |\n";
  }
  bool any = false;
  for (const SceneResult& r : s.scenes) {
    for (const ThresholdCheck& c : r.checks) {
      if (c.passed) continue;
      if (!any) md << "\n## Failures\n\n";
      any = true;
      md << "- " << c.Describe() << "\n";
    }
    if (r.status == "error") {
      if (!any) md << "\n## Failures\n\n";
      any = true;
      md << "- " << r.name << ": " << r.message << "\n";
    }
  }
  return md.str();
}

void WriteSummary(const fs::path& dir, const BenchSummary& s) {
  WriteFileAtomic(dir / "summary.json", SummaryJson(s).dump(2) + "\n");
  WriteFileAtomic(dir / "summary.md", SummaryMarkdown(s));
  std::vector<ThresholdCheck> checks;
  for (const SceneResult& r : s.scenes) {
    checks.insert(checks.end(), r.checks.begin(), r.checks.end());
  }
  std::string xml = JUnitXml(checks, "qmocap-bench");
  // Scenes that errored have no checks; give each a failing test case.
  std::string errors;
  for (const SceneResult& r : s.scenes) {
    if (r.status != "error") continue;
    std::string msg;
    for (char c : r.message) {
      msg += c == '"'   ? std::string("&quot;")
             : c == '<' ? std::string("&lt;")
             : c == '>' ? std::string("&gt;")
             : c == '&' ? std::string("&amp;")
                        : std::string(1, c);
    }
    errors += "  <testsuite name=\"" + r.name +
              "\" tests=\"1\" failures=\"0\" errors=\"1\">\n    <testcase "
              "classname=\"qmocap.bench." +
              r.name + "\" name=\"run\"><error message=\"" + msg +
              "\"/></testcase>\n  </testsuite>\n";
  }
  const std::size_t end = xml.rfind("</testsuites>");
  xml.insert(end, errors);
  WriteFileAtomic(dir / "junit.xml", xml);
}

BenchSummary MergeResults(const std::vector<fs::path>& dirs,
                          const fs::path& out_dir, bool force) {
  if (dirs.empty())
    throw InputError("", "merge", "needs at least one RESULTS_DIR");
  if (!force && fs::exists(out_dir / "summary.json")) {
    throw InputError(out_dir.string(), "",
                     "already holds results (summary.json); pass --force");
  }
  for (const fs::path& d : dirs) {
    std::error_code ec;
    if (fs::equivalent(d, out_dir, ec)) {
      throw InputError(out_dir.string(), "",
                       "the merged folder must not be one of the inputs");
    }
  }
  BenchSummary merged;
  std::set<std::string> seen;
  std::vector<std::pair<fs::path, std::string>> copies;  // (from dir, scene)
  std::set<std::string> shards;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const fs::path file = dirs[i] / "summary.json";
    if (!fs::exists(file))
      throw InputError(file.string(), "", "does not exist");
    json j;
    try {
      j = json::parse(ReadFileBytes(file));
    } catch (const json::exception& e) {
      throw InputError(file.string(), "",
                       std::string("not valid JSON: ") + e.what());
    }
    BenchSummary part = SummaryFromJson(j, file.string());
    if (i == 0) {
      merged = part;
      merged.scenes.clear();
    }
    shards.insert(part.shard);
    for (SceneResult& r : part.scenes) {
      if (!seen.insert(r.name).second) {
        throw InputError(
            file.string(), r.name,
            "scene appears in more than one of the merged results");
      }
      copies.emplace_back(dirs[i], r.name);
      merged.scenes.push_back(std::move(r));
    }
  }
  std::sort(merged.scenes.begin(), merged.scenes.end(),
            [](const SceneResult& a, const SceneResult& b) {
              return a.name < b.name;
            });
  merged.shard = "merged";
  for (const std::string& s : shards) merged.shard += " " + s;

  fs::create_directories(out_dir);
  StagedDir staged(out_dir / "scenes", force);
  for (const auto& [from, scene] : copies) {
    const fs::path src = from / "scenes" / scene;
    if (fs::exists(src)) {
      fs::copy(src, staged.path() / scene, fs::copy_options::recursive);
    }
  }
  staged.Commit();
  WriteSummary(out_dir, merged);
  return merged;
}

}  // namespace qmocap::eval
