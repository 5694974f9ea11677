// The GL lifecycle lock (src/env/head/osmesa_context.hpp): a world is not made while another draws,
// and worlds draw side by side.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <shared_mutex>
#include <thread>

#include "../../src/env/head/osmesa_context.hpp"
#include "anv1/env/head_world.hpp"

using namespace anv1;
using namespace std::chrono_literals;

TEST(GlLifecycle, AWorldIsNotMadeWhileAnotherDraws) {
  auto model = HeadModel::load("");
  std::atomic<bool> made{false};
  std::thread maker;
  {
    std::shared_lock<std::shared_mutex> drawing(head_detail::gl_lifecycle_mutex());  // as render() holds it
    maker = std::thread([&] {
      HeadWorld w(HeadWorldConfig{}, model);
      made = true;
    });
    std::this_thread::sleep_for(300ms);
    EXPECT_FALSE(made.load()) << "a world was made while another drew";
  }
  maker.join();
  EXPECT_TRUE(made.load());
}

TEST(GlLifecycle, WorldsDrawSideBySide) {
  auto model = HeadModel::load("");
  HeadWorld a(HeadWorldConfig{}, model);
  a.reset(StartSide::Left, 1);
  std::shared_lock<std::shared_mutex> other(head_detail::gl_lifecycle_mutex());  // another world drawing
  const Image frame = a.render();  // takes the lock shared too: no wait
  EXPECT_EQ(frame.width, 64);
}
