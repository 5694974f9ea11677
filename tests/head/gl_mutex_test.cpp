// The process-wide GL lock and llvmpipe's threading (src/env/head/osmesa_context.hpp): no GL call of
// one world runs while another world's does, and llvmpipe rasterizes in the caller's thread.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "../../src/env/head/osmesa_context.hpp"
#include "anv1/env/head_world.hpp"

using namespace anv1;
using namespace std::chrono_literals;

namespace {

// The names of this process's threads (/proc/self/task/*/comm).
std::vector<std::string> thread_names() {
  std::vector<std::string> names;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    std::getline(comm, name);
    names.push_back(name);
  }
  return names;
}

}  // namespace

TEST(GlMutex, AWorldIsNotMadeWhileAnotherWorldUsesGl) {
  auto model = HeadModel::load("");
  std::atomic<bool> made{false};
  std::thread maker;
  {
    std::lock_guard<std::mutex> other(head_detail::gl_mutex());  // as another world's render holds it
    maker = std::thread([&] {
      HeadWorld w(HeadWorldConfig{}, model);
      made = true;
    });
    std::this_thread::sleep_for(300ms);
    EXPECT_FALSE(made.load()) << "a world was made while another used GL";
  }
  maker.join();
  EXPECT_TRUE(made.load());
}

TEST(GlMutex, ARenderWaitsWhileAnotherWorldUsesGl) {
  auto model = HeadModel::load("");
  HeadWorld a(HeadWorldConfig{}, model);
  a.reset(StartSide::Left, 1);
  const Image alone = a.render();
  std::atomic<bool> drawn{false};
  Image frame;
  std::thread drawer;
  {
    std::lock_guard<std::mutex> other(head_detail::gl_mutex());
    drawer = std::thread([&] {
      frame = a.render();
      drawn = true;
    });
    std::this_thread::sleep_for(300ms);
    EXPECT_FALSE(drawn.load()) << "a world drew while another used GL";
  }
  drawer.join();
  ASSERT_TRUE(drawn.load());
  EXPECT_EQ(frame.data, alone.data);
}

// In a fresh process (the death-test child re-runs this binary), so that the user's setting comes
// before the process's first context, as it would in a real run.
TEST(GlMutex, LlvmpipeRasterizesInTheCallingThreadWhateverTheUserSet) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        setenv("LP_NUM_THREADS", "4", 1);
        auto model = HeadModel::load("");
        HeadWorld w(HeadWorldConfig{}, model);
        w.reset(StartSide::Center, 1);
        (void)w.render();
        const char* value = std::getenv("LP_NUM_THREADS");
        if (!value || std::strcmp(value, "0") != 0) {
          std::fprintf(stderr, "LP_NUM_THREADS=%s\n", value ? value : "(unset)");
          std::exit(1);
        }
        for (const std::string& name : thread_names())
          if (name.rfind("llvmpipe-", 0) == 0) {
            std::fprintf(stderr, "an llvmpipe rasterizer thread: %s\n", name.c_str());
            std::exit(1);
          }
        std::exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}
