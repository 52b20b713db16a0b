// Small sequence and tracker-output folders written by the tests themselves.
#ifndef QMOCAP_TESTS_EVAL_EVAL_TEST_UTIL_H_
#define QMOCAP_TESTS_EVAL_EVAL_TEST_UTIL_H_

#include <filesystem>
#include <string>
#include <vector>

#include "tracker/model/pose_csv.h"
#include "tracker/model/sequence.h"

namespace qmocap::eval::testing {

// A fresh, empty folder under the test's temporary directory.
std::filesystem::path FreshDir(const std::string& name);

// A smooth motion of every DOF well inside the joint limits.
PoseTable SmoothMotion(int frames);

// Writes SEQ_DIR with sequence.yaml (default camera and model, `fixed` DOFs
// fixed) and groundtruth.csv from `motion`.
SequenceInfo WriteSequence(const std::filesystem::path& seq_dir,
                           const PoseTable& motion,
                           const std::string& scene_file = "scenes/test.yaml",
                           const std::vector<int>& fixed = {});

// Writes OUT_DIR/estimate.csv and, with fps > 0, a run.json.
void WriteEstimate(const std::filesystem::path& out_dir,
                   const PoseTable& estimate, double fps = 0.0);

// `table` with `offset_deg` added to DOF `dof` in every frame.
PoseTable Perturbed(const PoseTable& table, int dof, double offset_deg);

std::string ReadText(const std::filesystem::path& path);
void WriteText(const std::filesystem::path& path, const std::string& text);

// Runs a shell command line, stdout and stderr into *output; returns the
// exit code (or -1 when it did not exit normally).
int RunCommand(const std::string& command, std::string* output);

}  // namespace qmocap::eval::testing

#endif  // QMOCAP_TESTS_EVAL_EVAL_TEST_UTIL_H_
