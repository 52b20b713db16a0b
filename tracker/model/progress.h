// Progress reporting for long commands: a bar redrawn in place on a terminal
// (done/total, rate, ETA and a free-form field), a plain line every 10% when
// stderr is not a terminal, nothing with quiet.
#ifndef QMOCAP_TRACKER_MODEL_PROGRESS_H_
#define QMOCAP_TRACKER_MODEL_PROGRESS_H_

#include <chrono>
#include <string>

namespace qmocap {

class Progress {
 public:
  Progress(std::string label, int total, bool quiet);
  ~Progress();
  // `done` items finished; `extra` is shown after the rate (e.g. "ESS 231").
  void Update(int done, const std::string& extra = "");
  void Finish(const std::string& extra = "");

 private:
  std::string label_;
  int total_;
  bool quiet_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_PROGRESS_H_
