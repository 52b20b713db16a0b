#include "tracker/pf/thread_pool.h"

#include <algorithm>
#include <atomic>
#include <exception>

namespace qmocap::pf {

ThreadPool::ThreadPool(int threads) : threads_(std::max(1, threads)) {
  workers_.reserve(threads_ - 1);
  for (int w = 1; w < threads_; ++w) {
    workers_.emplace_back([this, w] { WorkerLoop(w); });
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::WorkerLoop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* job = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;
    }
    std::exception_ptr error;
    try {
      (*job)(worker);
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (error && !error_) error_ = error;
      if (--pending_ == 0) done_cv_.notify_one();
    }
  }
}

void ThreadPool::RunOnAll(const std::function<void(int worker)>& fn) {
  if (threads_ == 1) {
    fn(0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    pending_ = threads_ - 1;
    error_ = nullptr;
    ++generation_;
  }
  start_cv_.notify_all();
  std::exception_ptr mine;
  try {
    fn(0);
  } catch (...) {
    mine = std::current_exception();
  }
  std::exception_ptr theirs;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return pending_ == 0; });
    job_ = nullptr;
    theirs = error_;
  }
  if (mine) std::rethrow_exception(mine);
  if (theirs) std::rethrow_exception(theirs);
}

void ThreadPool::ParallelFor(
    int n, const std::function<void(int begin, int end, int worker)>& fn) {
  if (n <= 0) return;
  const int t = threads_;
  RunOnAll([&](int worker) {
    const int begin = static_cast<int>(static_cast<long long>(n) * worker / t);
    const int end =
        static_cast<int>(static_cast<long long>(n) * (worker + 1) / t);
    if (begin < end) fn(begin, end, worker);
  });
}

void ThreadPool::ParallelForDynamic(
    int n, int grain,
    const std::function<void(int begin, int end, int worker)>& fn,
    const std::function<void()>* first) {
  grain = std::max(1, grain);
  std::atomic<int> next{0};
  const auto claim = [&](int worker) {
    for (;;) {
      const int begin = next.fetch_add(grain, std::memory_order_relaxed);
      if (begin >= n) return;
      fn(begin, std::min(n, begin + grain), worker);
    }
  };
  if (threads_ == 1) {
    if (first != nullptr) (*first)();
    claim(0);
    return;
  }
  RunOnAll([&](int worker) {
    if (worker == 0 && first != nullptr) (*first)();
    claim(worker);
  });
}

}  // namespace qmocap::pf
