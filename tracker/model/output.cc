#include "tracker/model/output.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "tracker/model/error.h"

namespace qmocap {
namespace fs = std::filesystem;
namespace {

std::string UniqueSuffix() {
  static std::atomic<unsigned> counter{0};
  return ".tmp-" + std::to_string(::getpid()) + "-" +
         std::to_string(counter.fetch_add(1));
}

}  // namespace

void CheckOverwrite(const fs::path& path, bool force) {
  std::error_code ec;
  if (fs::exists(path, ec) && !force) {
    throw InputError(path.string(), "",
                     "already exists; pass --force to replace it");
  }
}

StagedDir::StagedDir(fs::path final_dir, bool force)
    : final_(std::move(final_dir)), force_(force) {
  if (final_.has_filename() == false) final_ = final_.parent_path();
  CheckOverwrite(final_, force_);
  staging_ = final_;
  staging_ += UniqueSuffix();
  std::error_code ec;
  if (!final_.parent_path().empty()) {
    fs::create_directories(final_.parent_path(), ec);
  }
  if (!fs::create_directory(staging_, ec) || ec) {
    throw InputError(staging_.string(), "",
                     "cannot create output folder: " + ec.message());
  }
}

StagedDir::~StagedDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedDir::Commit() {
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    if (!force_) {
      throw InputError(final_.string(), "",
                       "appeared while writing; pass --force to replace it");
    }
    // Move the old result aside first so that a failure leaves one of the two.
    fs::path old = final_;
    old += UniqueSuffix() + "-old";
    fs::rename(final_, old, ec);
    if (ec) {
      throw InputError(final_.string(), "", "cannot replace: " + ec.message());
    }
    fs::rename(staging_, final_, ec);
    if (ec) {
      fs::rename(old, final_);
      throw InputError(final_.string(), "", "cannot replace: " + ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_, final_, ec);
    if (ec) {
      throw InputError(final_.string(), "", "cannot create: " + ec.message());
    }
  }
  committed_ = true;
}

void WriteFileAtomic(const fs::path& path, std::string_view content) {
  fs::path tmp = path;
  tmp += UniqueSuffix();
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    throw InputError(path.string(), "",
                     std::string("cannot write: ") + std::strerror(errno));
  }
  const std::size_t n = std::fwrite(content.data(), 1, content.size(), f);
  const int flush_err = std::fflush(f);
  const int close_err = std::fclose(f);
  if (n != content.size() || flush_err != 0 || close_err != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw InputError(
        path.string(), "",
        std::string("write failed (disk full?): ") + std::strerror(err));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path.string(), "",
                     "cannot rename into place: " + ec.message());
  }
}

}  // namespace qmocap
