// Loading what qmocap-eval scores: a sequence folder (sequence.yaml,
// groundtruth.csv) and a tracker output folder (estimate.csv, run.json).
#ifndef QMOCAP_EVAL_INPUT_H_
#define QMOCAP_EVAL_INPUT_H_

#include <filesystem>
#include <optional>
#include <string>

#include "eval/metrics.h"
#include "tracker/model/pose_csv.h"
#include "tracker/model/sequence.h"

namespace qmocap::eval {

struct EvalInput {
  std::filesystem::path seq_dir;
  std::filesystem::path out_dir;
  SequenceInfo info;
  PoseTable groundtruth;
  PoseTable estimate;
  std::optional<RunInfo> run;  // absent when OUT_DIR has no run.json
  std::string scene;           // the stem of info.scene_file ("" if none)
};

// Reads and cross-checks both folders: the ground truth must have exactly the
// frames 0..frame_count-1 of sequence.yaml, the estimate only ground-truth
// frames and, without allow_partial, all of them. Throws InputError naming the
// file and what is wrong.
EvalInput LoadEvalInput(const std::filesystem::path& seq_dir,
                        const std::filesystem::path& out_dir,
                        bool allow_partial);

// Parses run.json; throws InputError on malformed JSON or a field of the
// wrong type. Unknown fields are kept out of RunInfo but are not errors.
RunInfo ReadRunJson(const std::filesystem::path& path);

// The scene name of a scene file path: its file name without extension.
std::string SceneName(const std::string& scene_file);

}  // namespace qmocap::eval

#endif  // QMOCAP_EVAL_INPUT_H_
