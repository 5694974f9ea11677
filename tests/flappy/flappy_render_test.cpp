// Rendering for people: the frame shows the game's state, and recorders write videos and PNG frames.
#include <gtest/gtest.h>

#include <filesystem>

#include "anv1/env/flappy_render.hpp"

namespace anv1 {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  fs::path p = fs::path(ANV1_BINARY_DIR) / "test_scratch" / "flappy" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(FlappyRender, DrawsPipesGroundAndLivingBirdsWhereTheyAre) {
  FlappyGame g(FlappyConfig{}, 2, 1);
  for (int f = 0; f < 60; ++f) g.step({static_cast<std::uint8_t>(g.bird(0).y > 250), static_cast<std::uint8_t>(g.bird(1).y > 200)});
  ASSERT_EQ(g.alive(), 2);
  Image img = render_flappy(g, FlappyOverlay{3, "test"});
  ASSERT_EQ(img.width, 288);
  ASSERT_EQ(img.height, 512);
  const FlappyConfig& c = g.config();
  // Inside the first pipe (below its gap): pipe green.
  FlappyPipe p = g.pipes().front();
  const std::uint8_t* px = img.pixel(static_cast<int>(p.x + c.pipe_width / 2), static_cast<int>(p.gap_top + c.pipe_gap + 60));
  EXPECT_GT(px[1], px[0]);
  EXPECT_GT(px[1], px[2]);
  // The ground is sand-coloured.
  px = img.pixel(10, 480);
  EXPECT_GT(px[0], 200);
  // Bird 0's centre is red (the lead bird), a sky pixel far from anything is sky-blue.
  px = img.pixel(static_cast<int>(c.bird_x + c.bird_width / 2), static_cast<int>(g.bird(0).y + c.bird_height / 2));
  EXPECT_GT(px[0], 200);
  EXPECT_LT(px[2], 100);
  px = img.pixel(20, 30);
  EXPECT_GT(px[2], px[0]);
  Image big = render_flappy(g, {}, 2);
  EXPECT_EQ(big.width, 576);
  EXPECT_THROW(render_flappy(g, {}, 0), std::invalid_argument);
}

TEST(FlappyRender, RecordersWritePngFramesAndAnMjpgVideo) {
  FlappyGame g(FlappyConfig{}, 1, 1);
  const fs::path dir = scratch("rec");
  {
    FlappyRecorder frames(dir / "frames", FlappyRecorder::Kind::Frames);
    FlappyRecorder video(dir / "game.avi", FlappyRecorder::Kind::Video);
    for (int f = 0; f < 5; ++f) {
      Image img = render_flappy(g);
      frames.write(img);
      video.write(img);
      g.step({0});
    }
    EXPECT_EQ(frames.frames(), 5);
  }
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000000.png"));
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000004.png"));
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_000005.png"));
  ASSERT_TRUE(fs::exists(dir / "game.avi"));
  EXPECT_GT(fs::file_size(dir / "game.avi"), 1000u);
  EXPECT_THROW(FlappyRecorder(dir / "missing" / "x.avi", FlappyRecorder::Kind::Video), std::runtime_error);
}

}  // namespace
}  // namespace anv1
