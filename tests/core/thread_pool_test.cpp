// The thread pool: every index once, the first exception re-thrown, worker indices in range.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "anv1/core/thread_pool.hpp"

using namespace anv1;

TEST(ThreadPool, RunsEveryIndexExactlyOnceOnAnyThreadCount) {
  for (int threads : {1, 2, 5}) {
    ThreadPool pool(threads);
    std::vector<std::atomic<int>> hits(1000);
    pool.parallel_for(1000, [&](int i) { hits[static_cast<std::size_t>(i)]++; });
    for (auto& h : hits) EXPECT_EQ(h.load(), 1);
  }
}

TEST(ThreadPool, WorkerIndicesLieInZeroToSize) {
  ThreadPool pool(3);
  std::atomic<int> bad{0};
  pool.parallel_for_worker(200, [&](int, int w) { bad += (w < 0 || w >= pool.size()); });
  EXPECT_EQ(bad.load(), 0);
}

TEST(ThreadPool, RethrowsTheFirstExceptionAndStaysUsable) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.parallel_for(10, [](int i) { if (i == 3) throw std::runtime_error("boom"); }), std::runtime_error);
  std::atomic<int> n{0};
  pool.parallel_for(10, [&](int) { ++n; });
  EXPECT_EQ(n.load(), 10);
}

TEST(ThreadPool, ThreadCountOutsideItsRangeIsRefused) {
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
  EXPECT_THROW(ThreadPool(1025), std::invalid_argument);
}
