// Each world's GL in a render process of its own (src/env/head/render_process.hpp): frames through the
// process, what the process holds, and one misbehaviour per test (its death, a signal, a fork of the
// parent, the parent's death, a context it cannot make).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "../../src/env/head/head_model.hpp"
#include "../../src/env/head/render_process.hpp"
#include "../../src/env/head/scene_renderer.hpp"
#include "anv1/env/head_world.hpp"

using namespace anv1;
using namespace anv1::head_detail;
using namespace std::chrono_literals;

namespace {

// One renderer on the built-in model with its own physics state, as a HeadWorld holds them.
struct Rig {
  std::shared_ptr<const HeadModel> model = HeadModel::load("");
  const HeadModel::Impl& M = model->impl();
  mjData* d = mj_makeData(M.m);
  SceneRenderer renderer{M, settings()};

  static RenderSettings settings() {
    RenderSettings s;
    s.tan_half_fovy = std::tan(47.64 / 2 * 3.14159265358979323846 / 180);
    return s;
  }
  Rig() { mj_forward(M.m, d); }
  ~Rig() { mj_deleteData(d); }

  Image frame(double yaw_offset = 0.0) {
    ObjectSpec o;
    o.position = {1.0, yaw_offset, 0.45};
    Image out;
    renderer.render(d, o, SceneLook{}, out);
    return out;
  }
};

// Names in /proc/<pid>/<what> (its threads, its descriptors).
std::vector<std::string> entries(pid_t pid, const char* what) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/" + what))
    names.push_back(e.path().filename().string());
  return names;
}

// Whether `pid` is gone (or a zombie nobody reaps: gone as far as its work goes).
bool gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  if (!stat) return true;
  std::string line;
  std::getline(stat, line);
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';
}

}  // namespace

TEST(RenderProcess, EachRendererDrawsInAChildOfItsOwn) {
  Rig a, b;
  EXPECT_NE(a.renderer.render_pid(), getpid());
  EXPECT_NE(a.renderer.render_pid(), b.renderer.render_pid());
  EXPECT_FALSE(gone(a.renderer.render_pid()));
  const Image frame = a.frame();
  EXPECT_EQ(frame.width, 64);
  EXPECT_EQ(frame.height, 64);
  EXPECT_EQ(frame.data, b.frame().data) << "the same scene drawn by two processes differs";
}

TEST(RenderProcess, TwoThreadsDrawAtOnceAndEachGetsItsOwnFrames) {
  Rig a, b;
  const Image left = a.frame(0.2), right = b.frame(-0.2);
  ASSERT_NE(left.data, right.data);
  int bad_a = 0, bad_b = 0;
  std::thread ta([&] {
    for (int i = 0; i < 200; ++i) bad_a += a.frame(0.2).data != left.data;
  });
  std::thread tb([&] {
    for (int i = 0; i < 200; ++i) bad_b += b.frame(-0.2).data != right.data;
  });
  ta.join();
  tb.join();
  EXPECT_EQ(bad_a, 0);
  EXPECT_EQ(bad_b, 0);
}

TEST(RenderProcess, LlvmpipeRasterizesInItsMainThreadWhateverTheUserSet) {
  setenv("LP_NUM_THREADS", "4", 1);  // would start llvmpipe-0..3
  Rig r;
  unsetenv("LP_NUM_THREADS");
  (void)r.frame();
  const pid_t pid = r.renderer.render_pid();
  for (const std::string& task : entries(pid, "task")) {
    std::ifstream comm("/proc/" + std::to_string(pid) + "/task/" + task + "/comm");
    std::string name;
    std::getline(comm, name);
    EXPECT_NE(name.rfind("llvmpipe-", 0), 0u) << "a rasterizer thread in the render process: " << name;
  }
}

TEST(RenderProcess, ItHoldsNoDescriptorButItsSocketAndMemory) {
  Rig a, b;  // b's process was started while a's socket was open here
  (void)b.frame();
  const auto fds = entries(b.renderer.render_pid(), "fd");
  EXPECT_EQ(fds.size(), 5u) << "stdin, stdout, stderr, its socket and the shared memory";
}

TEST(RenderProcess, AKilledProcessIsOneClearErrorOnEveryLaterDraw) {
  Rig r;
  (void)r.frame();
  const pid_t pid = r.renderer.render_pid();
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  for (int i = 0; i < 2; ++i) {
    try {
      (void)r.frame();
      FAIL() << "a draw through a dead process returned";
    } catch (const MujocoError& e) {
      EXPECT_EQ(std::string(e.what()), "the render process (pid " + std::to_string(pid) + ") was killed by signal 9 (Killed)");
    }
  }
}

TEST(RenderProcess, CtrlCIsLeftToTheParent) {
  Rig r;
  const Image before = r.frame();
  ASSERT_EQ(kill(r.renderer.render_pid(), SIGINT), 0);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(r.frame().data, before.data);
}

TEST(RenderProcess, ARendererEndingReapsItsProcess) {
  pid_t pid;
  {
    Rig r;
    (void)r.frame();
    pid = r.renderer.render_pid();
  }
  EXPECT_EQ(kill(pid, 0), -1) << "the render process outlived its renderer (or was left a zombie)";
  EXPECT_EQ(errno, ESRCH);
}

TEST(RenderProcess, AForkedProcessDrawsThroughARenderProcessOfItsOwn) {
  Rig r;
  const Image before = r.frame();
  const pid_t original = r.renderer.render_pid();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The copy's frames come from a new render process; the original one is the parent's.
    const bool same = r.frame().data == before.data;
    _exit(same && r.renderer.render_pid() != original ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(r.renderer.render_pid(), original);
  EXPECT_EQ(r.frame().data, before.data) << "the fork's renderer disturbed the parent's";
}

TEST(RenderProcess, ItEndsWhenItsParentDies) {
  int pipe_fd[2];
  ASSERT_EQ(pipe(pipe_fd), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(pipe_fd[0]);
    Rig r;
    (void)r.frame();
    const pid_t p = r.renderer.render_pid();
    (void)!write(pipe_fd[1], &p, sizeof(p));
    kill(getpid(), SIGKILL);  // no destructor runs
  }
  close(pipe_fd[1]);
  pid_t render = 0;
  ASSERT_EQ(read(pipe_fd[0], &render, sizeof(render)), static_cast<ssize_t>(sizeof(render)));
  close(pipe_fd[0]);
  waitpid(child, nullptr, 0);
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!gone(render) && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  EXPECT_TRUE(gone(render)) << "the render process outlived its parent by 10 s";
}

TEST(RenderProcess, AContextItCannotMakeIsItsReason) {
  auto model = HeadModel::load("");
  mjModel sized = *model->impl().m;
  sized.vis.global.offwidth = 8;  // smaller than the image asked for
  sized.vis.global.offheight = 8;
  sized.vis.quality.shadowsize = 0;
  try {
    RenderProcess p(&sized, {-1, -1, -1, -1}, 64, 64, 200);
    FAIL() << "a renderer with a framebuffer smaller than its image was made";
  } catch (const MujocoError& e) {
    EXPECT_STREQ(e.what(), "offscreen framebuffer smaller than the image");
  }
}
