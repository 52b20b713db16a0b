// The default worker count of the commands: every hardware thread, at least
// one (std::thread::hardware_concurrency() may return 0).
#ifndef QMOCAP_TRACKER_MODEL_THREADS_H_
#define QMOCAP_TRACKER_MODEL_THREADS_H_

#include <algorithm>
#include <thread>

namespace qmocap {

inline int HardwareThreads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace qmocap

#endif  // QMOCAP_TRACKER_MODEL_THREADS_H_
