// WorkerSet: made on first use, checked, bounded by max_workers, all made before a pooled run.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <stdexcept>

#include "anv1/tasks/worker_set.hpp"

using anv1::ThreadPool;
using anv1::WorkerSet;

namespace {
struct Counter {
  int id = 0;
};
}  // namespace

TEST(WorkerSet, RefusesNoFactoryAndNoWorkers) {
  EXPECT_THROW(WorkerSet<Counter>({}, 1, {}, "T"), std::invalid_argument);
  EXPECT_THROW(WorkerSet<Counter>([] { return Counter{}; }, 0, {}, "T"), std::invalid_argument);
}

TEST(WorkerSet, AWorkerTheCheckRefusesIsNotKept) {
  int made = 0;
  WorkerSet<Counter> set([&] { return Counter{++made}; }, 2,
                         [&](const Counter& c) {
                           if (c.id == 1) throw std::runtime_error("bad first worker");
                         },
                         "T");
  EXPECT_THROW(set.get(0), std::runtime_error);
  EXPECT_EQ(set.get(0).id, 2);  // made again, not the refused one
  EXPECT_EQ(set.get(0).id, 2);  // and kept
}

TEST(WorkerSet, MakeIsBoundedByMaxWorkersAndAtLeastOne) {
  int made = 0;
  WorkerSet<Counter> set([&] { return Counter{++made}; }, 2, {}, "T");
  set.make(0);
  EXPECT_EQ(made, 1);
  set.make(5);
  EXPECT_EQ(made, 2);
}

TEST(WorkerSet, FewerWorkersThanPoolThreadsRunInTurnOnWorkerZero) {
  std::atomic<int> made{0};
  WorkerSet<Counter> set([&] { return Counter{++made}; }, 1, {}, "T");  // one robot
  ThreadPool pool(3);
  std::vector<int> ids;
  set.run(5, &pool, [&](int, Counter& c) { ids.push_back(c.id); });  // in turn: no race on ids
  EXPECT_EQ(ids, std::vector<int>(5, 1));
  EXPECT_EQ(made.load(), 1);
}

TEST(WorkerSet, MakeBuildsTheMissingWorkersAtOnce) {
  std::atomic<int> inside{0}, most{0};
  WorkerSet<Counter> set(
      [&] {
        const int now = ++inside;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
        // Wait (bounded) for the other two: built one after another, each would wait out the bound alone.
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (most.load() < 3 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
        --inside;
        return Counter{now};
      },
      3, {}, "T");
  set.make(3);
  EXPECT_EQ(most.load(), 3) << "the workers were built one after another";
}

TEST(WorkerSet, AFailedBuildIsThrownAndTheOthersAreKept) {
  std::atomic<int> calls{0};
  WorkerSet<Counter> set(
      [&] {
        if (++calls == 2) throw std::runtime_error("no robot");
        return Counter{calls.load()};
      },
      3, {}, "T");
  EXPECT_THROW(set.make(3), std::runtime_error);
  // Builds not yet begun when the failure came may be skipped (2 or 3 calls); either way the next make
  // builds only what is missing: the failed one and any skipped, never one that was kept.
  const int first = calls.load();
  ASSERT_TRUE(first == 2 || first == 3) << first;
  set.make(3);
  EXPECT_EQ(calls.load(), 4);
}
