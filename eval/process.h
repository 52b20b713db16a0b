// Running other programs: qmocap-bench drives qmocap-synth and qmocap-track as
// subprocesses, and qmocap-eval draws its plots with gnuplot.
#ifndef QMOCAP_EVAL_PROCESS_H_
#define QMOCAP_EVAL_PROCESS_H_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace qmocap::eval {

struct ProcessResult {
  int exit_code = -1;  // valid when !signaled
  bool signaled = false;
  int signal = 0;

  bool ok() const { return !signaled && exit_code == 0; }
  // "exit code 3" or "killed by signal 11 (Segmentation fault)".
  std::string Describe() const;
};

// Runs argv[0] (a path, not searched on PATH) with `argv`, stdin from
// /dev/null, stdout to `stdout_path` and stderr to `stderr_path` (both appended
// to; the same file may be given twice), in `working_dir` when not empty.
// Throws InputError when it cannot be started.
ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::filesystem::path& stdout_path,
                         const std::filesystem::path& stderr_path,
                         const std::filesystem::path& working_dir = {});

// The folder of the running executable (via /proc/self/exe).
std::filesystem::path SelfExecutableDir();

// The first executable file `name` in the folders of $PATH.
std::optional<std::filesystem::path> FindOnPath(const std::string& name);

// True when `path` is a regular file we may execute.
bool IsExecutable(const std::filesystem::path& path);

// The last `max_lines` lines of a text file ("" if unreadable).
std::string TailOfFile(const std::filesystem::path& path, int max_lines);

// A command line for messages, arguments quoted where needed.
std::string ShellQuote(const std::vector<std::string>& argv);

}  // namespace qmocap::eval

#endif  // QMOCAP_EVAL_PROCESS_H_
