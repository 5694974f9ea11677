#pragma once
/// \file The per-thread workers of a robot task (CenterTask, TrackTask): made by a factory on first
/// use, at most one per pool thread and at most `max_workers` (1 for one physical robot), and the rule
/// that runs a generation's episodes on them.

#include <algorithm>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "anv1/core/thread_pool.hpp"

namespace anv1 {

template <class Worker>
class WorkerSet {
 public:
  using Factory = std::function<Worker()>;
  /// `check` refuses a worker the factory made wrongly (throws; the worker is not kept). `who` names
  /// the task in errors. Throws std::invalid_argument for no factory or max_workers < 1.
  WorkerSet(Factory make, int max_workers, std::function<void(const Worker&)> check, std::string who)
      : make_(std::move(make)), max_workers_(max_workers), check_(std::move(check)), who_(std::move(who)) {
    if (!make_) throw std::invalid_argument(who_ + ": a worker factory is required");
    if (max_workers_ < 1) throw std::invalid_argument(who_ + ": max_workers must be >= 1");
  }

  int max_workers() const { return max_workers_; }

  /// Worker `index`, made now if it does not exist yet (threads may ask at once).
  Worker& get(int index) {
    std::lock_guard<std::mutex> lk(mutex_);
    if (static_cast<int>(workers_.size()) <= index) workers_.resize(static_cast<std::size_t>(index) + 1);
    auto& w = workers_[static_cast<std::size_t>(index)];
    if (!w) {
      auto made = std::make_unique<Worker>(make_());
      if (check_) check_(*made);
      w = std::move(made);
    }
    return *w;
  }

  /// Makes workers 0..count-1 (at least one, at most max_workers) that do not exist yet; several at
  /// once, each on a thread of its own, so that a run's start does not grow with its threads (a head
  /// world's construction is mostly its render process starting, about 0.3 s, which does not wait for
  /// another's). The factory must allow that. On a failure the builds under way end, those not begun are
  /// skipped, the workers built are kept, and the first failure is thrown.
  void make(int count) {
    const int n = std::max(1, std::min(count, max_workers_));
    std::vector<int> missing;
    {
      std::lock_guard<std::mutex> lk(mutex_);
      if (static_cast<int>(workers_.size()) < n) workers_.resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i)
        if (!workers_[static_cast<std::size_t>(i)]) missing.push_back(i);
    }
    if (missing.size() < 2) {
      for (int i : missing) get(i);
      return;
    }
    std::vector<std::unique_ptr<Worker>> made(missing.size());
    ThreadPool builders(static_cast<int>(missing.size()));
    std::exception_ptr failure;
    try {
      builders.parallel_for(static_cast<int>(missing.size()), [&](int k) {
        auto w = std::make_unique<Worker>(make_());
        if (check_) check_(*w);
        made[static_cast<std::size_t>(k)] = std::move(w);
      });
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lk(mutex_);
    for (std::size_t k = 0; k < missing.size(); ++k)  // the ones made are kept, also after a failure
      if (made[k] && !workers_[static_cast<std::size_t>(missing[k])])
        workers_[static_cast<std::size_t>(missing[k])] = std::move(made[k]);
    if (failure) std::rethrow_exception(failure);
  }

  /// Runs one(k, worker) for k in 0..n-1: on the pool, one worker per pool thread, when there are
  /// workers enough; else in turn on worker 0 (one robot). On the pool every worker is made before the
  /// first episode: building one (a GL context, a LocNet import) while another thread renders and runs
  /// LocNet is not documented as safe by MuJoCo's GL loader or OpenCV's importers, and a run crashed
  /// once that way on a loaded machine.
  void run(int n, ThreadPool* pool, const std::function<void(int, Worker&)>& one) {
    if (pool && pool->size() > 1 && max_workers_ >= pool->size()) {
      make(pool->size());
      pool->parallel_for_worker(n, [&](int k, int worker_index) { one(k, get(worker_index)); });
    } else {
      for (int k = 0; k < n; ++k) one(k, get(0));
    }
  }

 private:
  Factory make_;
  int max_workers_;
  std::function<void(const Worker&)> check_;
  std::string who_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::mutex mutex_;
};

}  // namespace anv1
