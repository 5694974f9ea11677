#pragma once
/// \file A fixed pool of worker threads with a blocking parallel_for. Parallelism lives here only:
/// strategies are sequential and tasks get the pool through their EvalContext.

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "anv1/core/validate.hpp"

namespace anv1 {

/// Runs index ranges on `threads` workers (the calling thread is one of them).
class ThreadPool {
 public:
  /// `threads` >= 1; 1 runs everything on the calling thread.
  explicit ThreadPool(int threads = 1) {
    require_in("ThreadPool.threads", threads, 1, 1024);
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker_loop(i); });
  }
  ~ThreadPool() {
    {
      std::lock_guard<std::mutex> lk(m_);
      stop_ = true;
    }
    cv_.notify_all();
    for (auto& t : workers_) t.join();
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Number of threads, the caller included.
  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls f(i) for every i in [0, n), each exactly once, spread over the threads; returns when all are
  /// done. The first exception thrown by any f is re-thrown here (the others are dropped).
  /// Not re-entrant: f must not call parallel_for on the same pool.
  void parallel_for(int n, const std::function<void(int)>& f) {
    parallel_for_worker(n, [&f](int i, int) { f(i); });
  }

  /// As parallel_for, with the worker's index in [0, size()) as second argument, so that a task can
  /// keep per-worker state (a simulator, a GL context) without locking.
  void parallel_for_worker(int n, const std::function<void(int, int)>& f) {
    if (n <= 0) return;
    if (workers_.empty()) {
      for (int i = 0; i < n; ++i) f(i, 0);
      return;
    }
    {
      std::lock_guard<std::mutex> lk(m_);
      job_ = &f;
      n_ = n;
      next_ = 0;
      pending_ = static_cast<int>(workers_.size());
      error_ = nullptr;
      ++epoch_;
    }
    cv_.notify_all();
    run_items(0);
    std::unique_lock<std::mutex> lk(m_);
    done_cv_.wait(lk, [this] { return pending_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void worker_loop(int index) {
    unsigned long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lk(m_);
        cv_.wait(lk, [&] { return stop_ || epoch_ != seen; });
        if (stop_) return;
        seen = epoch_;
      }
      run_items(index);
      std::lock_guard<std::mutex> lk(m_);
      if (--pending_ == 0) done_cv_.notify_one();
    }
  }
  // Items are handed out one at a time, so uneven items balance; results never depend on who ran what
  // because f(i) is a function of i alone.
  void run_items(int worker) {
    for (;;) {
      int i;
      {
        std::lock_guard<std::mutex> lk(m_);
        if (next_ >= n_ || error_) return;
        i = next_++;
      }
      try {
        (*job_)(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lk(m_);
        if (!error_) error_ = std::current_exception();
      }
    }
  }

  std::vector<std::thread> workers_;
  std::mutex m_;
  std::condition_variable cv_, done_cv_;
  const std::function<void(int, int)>* job_ = nullptr;
  int n_ = 0, next_ = 0, pending_ = 0;
  unsigned long epoch_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace anv1
