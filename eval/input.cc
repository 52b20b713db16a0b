#include "eval/input.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tracker/model/error.h"

namespace qmocap::eval {
namespace fs = std::filesystem;

namespace {

std::optional<double> NumberField(const nlohmann::json& j, const char* key,
                                  const std::string& file) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  if (!j[key].is_number()) throw InputError(file, key, "must be a number");
  return j[key].get<double>();
}

std::optional<std::int64_t> IntField(const nlohmann::json& j, const char* key,
                                     const std::string& file) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  if (!j[key].is_number_integer()) {
    throw InputError(file, key, "must be an integer");
  }
  return j[key].get<std::int64_t>();
}

}  // namespace

std::string SceneName(const std::string& scene_file) {
  if (scene_file.empty()) return "";
  return fs::path(scene_file).stem().string();
}

RunInfo ReadRunJson(const fs::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(file, "", "cannot be read");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(file, "", "must hold a JSON object");
  RunInfo run;
  if (j.contains("version")) {
    if (!j["version"].is_string()) {
      throw InputError(file, "version", "must be a string");
    }
    run.version = j["version"].get<std::string>();
  }
  if (auto seed = IntField(j, "seed", file)) {
    if (*seed < 0) throw InputError(file, "seed", "must be >= 0");
    run.seed = static_cast<std::uint64_t>(*seed);
  } else if (j.contains("seed") && j["seed"].is_number_unsigned()) {
    run.seed = j["seed"].get<std::uint64_t>();
  }
  if (auto v = IntField(j, "threads", file)) run.threads = static_cast<int>(*v);
  if (auto v = IntField(j, "particles", file)) {
    run.particles = static_cast<int>(*v);
  }
  run.fps = NumberField(j, "fps", file);
  run.ms_per_frame_median = NumberField(j, "ms_per_frame_median", file);
  if (run.fps && !(*run.fps >= 0.0)) {
    throw InputError(file, "fps", "must be >= 0");
  }
  if (j.contains("skipped_frames")) {
    const nlohmann::json& s = j["skipped_frames"];
    if (!s.is_array()) {
      throw InputError(file, "skipped_frames", "must be a list of frames");
    }
    for (const nlohmann::json& f : s) {
      if (!f.is_number_integer()) {
        throw InputError(file, "skipped_frames", "must be a list of frames");
      }
      run.skipped_frames.push_back(f.get<int>());
    }
  }
  if (j.contains("config")) run.config_json = j["config"].dump();
  return run;
}

EvalInput LoadEvalInput(const fs::path& seq_dir, const fs::path& out_dir,
                        bool allow_partial) {
  EvalInput in;
  in.seq_dir = seq_dir;
  in.out_dir = out_dir;
  if (!fs::is_directory(seq_dir)) {
    throw InputError(seq_dir.string(), "", "is not a sequence folder");
  }
  if (!fs::is_directory(out_dir)) {
    throw InputError(out_dir.string(), "", "is not a tracker output folder");
  }
  in.info = ReadSequenceInfo(seq_dir);
  in.scene = SceneName(in.info.scene_file);

  const fs::path gt_path = seq_dir / "groundtruth.csv";
  if (!fs::exists(gt_path)) {
    throw InputError(gt_path.string(), "", "missing from the sequence folder");
  }
  in.groundtruth = ReadPoseCsv(gt_path.string());
  const int n = in.info.frame_count;
  bool gt_ok = static_cast<int>(in.groundtruth.frames.size()) == n;
  for (int i = 0; gt_ok && i < n; ++i) gt_ok = in.groundtruth.frames[i] == i;
  if (!gt_ok) {
    throw InputError(
        gt_path.string(), "",
        "must hold frames 0.." + std::to_string(n - 1) + " (frame_count " +
            std::to_string(n) + " in sequence.yaml), has " +
            std::to_string(in.groundtruth.frames.size()) + " rows");
  }

  const fs::path est_path = out_dir / "estimate.csv";
  if (!fs::exists(est_path)) {
    throw InputError(est_path.string(), "", "missing from the output folder");
  }
  in.estimate = ReadPoseCsv(est_path.string());
  ValidateEstimate(in.groundtruth, in.estimate, est_path.string(),
                   allow_partial);

  const fs::path run_path = out_dir / "run.json";
  if (fs::exists(run_path)) in.run = ReadRunJson(run_path);
  return in;
}

}  // namespace qmocap::eval
