#include "tracker/model/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace qmocap {

Progress::Progress(std::string label, int total, bool quiet)
    : label_(std::move(label)),
      total_(total),
      quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (!finished_ && tty_ && !quiet_) std::fputc('\n', stderr);
}

void Progress::Update(int done, const std::string& extra) {
  if (quiet_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
  if (tty_) {
    if (done < total_ && now - last_draw_ < std::chrono::milliseconds(100)) {
      return;
    }
    last_draw_ = now;
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * done / total_ : 0;
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %d/%d  %.1f/s  ETA %.0fs  %s\033[K",
                 label_.c_str(), bar.c_str(), done, total_, rate, eta,
                 extra.c_str());
  } else {
    const int decile = total_ > 0 ? 10 * done / total_ : 10;
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %d/%d (%d%%) %.1f/s ETA %.0fs %s\n",
                 label_.c_str(), done, total_, decile * 10, rate, eta,
                 extra.c_str());
  }
  std::fflush(stderr);
}

void Progress::Finish(const std::string& extra) {
  if (quiet_ || finished_) return;
  finished_ = true;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
          .count();
  std::fprintf(stderr, "%s%s: %d done in %.1fs (%.1f/s) %s\n",
               tty_ ? "\r\033[K" : "", label_.c_str(), total_, elapsed,
               elapsed > 0 ? total_ / elapsed : 0.0, extra.c_str());
}

}  // namespace qmocap
