// A fixed set of worker threads for data-parallel loops. The caller's thread
// takes part as worker 0, so ThreadPool(1) runs everything inline.
#ifndef QMOCAP_TRACKER_PF_THREAD_POOL_H_
#define QMOCAP_TRACKER_PF_THREAD_POOL_H_

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace qmocap::pf {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return threads_; }

  // Calls fn(worker) once on every worker 0..size()-1 and waits for all.
  // Exceptions thrown by fn are rethrown here (the first one).
  void RunOnAll(const std::function<void(int worker)>& fn);

  // Splits [0, n) into size() contiguous chunks and calls
  // fn(begin, end, worker) for each non-empty one. The split depends only on n
  // and size(); results must not depend on it (write per-item outputs).
  void ParallelFor(
      int n, const std::function<void(int begin, int end, int worker)>& fn);

  // Calls fn(begin, end, worker) on chunks of at most `grain` items of
  // [0, n), which the workers claim in order as they become free; worker 0
  // first runs `first` when it is given, and then joins in. Which worker
  // runs an item varies from run to run, so the result must depend only on
  // the item.
  void ParallelForDynamic(
      int n, int grain,
      const std::function<void(int begin, int end, int worker)>& fn,
      const std::function<void()>* first = nullptr);

 private:
  void WorkerLoop(int worker);

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  const std::function<void(int)>* job_ = nullptr;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace qmocap::pf

#endif  // QMOCAP_TRACKER_PF_THREAD_POOL_H_
