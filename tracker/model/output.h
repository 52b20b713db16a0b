// Atomic outputs: nothing partial is ever left under a result's final name.
#ifndef QMOCAP_TRACKER_MODEL_OUTPUT_H_
#define QMOCAP_TRACKER_MODEL_OUTPUT_H_

#include <filesystem>
#include <string>
#include <string_view>

namespace qmocap {

// A result folder built under a temporary sibling name and renamed onto
// `final_dir` by Commit(). Without `force` an existing `final_dir` is an
// InputError (thrown by the constructor). If Commit() is never called (an
// exception, an early return) the temporary folder is removed.
class StagedDir {
 public:
  StagedDir(std::filesystem::path final_dir, bool force);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  // Where to write now.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  // Replaces `final_dir` (removing an old one only now, if forced).
  void Commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool force_;
  bool committed_ = false;
};

// Writes `content` to `path` via a temporary file and rename. Throws
// InputError (naming the file) when the write fails, e.g. on a full disk.
void WriteFileAtomic(const std::filesystem::path& path,
                     std::string_view content);

// Throws InputError unless `path` can be overwritten: it must not exist, or
// `force` must be set.
void CheckOverwrite(const std::filesystem::path& path, bool force);

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_OUTPUT_H_
