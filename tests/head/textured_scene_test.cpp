// Textured rooms in the renderer: the plain room is unchanged by the room assets and by the new look
// fields at their defaults; patterns, light colour and clutter show; clutter is drawn only.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>
#include <string>

#include "anv1/core/validate.hpp"
#include "anv1/env/head_world.hpp"

namespace {

using anv1::ClutterShape;
using anv1::ClutterSpec;
using anv1::HeadWorld;
using anv1::HeadWorldConfig;
using anv1::Image;
using anv1::SceneLook;
using anv1::SurfaceTexture;

// The built-in scene without any room_ or photo_ texture or material: the scene as it was before textured rooms.
std::string mjcf_without_room_assets() {
  std::stringstream in(anv1::head_world_builtin_mjcf()), out;
  std::string line, element;
  // Each room_ asset element may span lines: drop from its opening line to the line closing it.
  bool dropping = false;
  while (std::getline(in, line)) {
    if (!dropping && std::regex_search(line, std::regex("<(texture|material) name=\"(room|photo)_"))) dropping = true;
    if (!dropping) out << line << "\n";
    if (dropping && line.find("/>") != std::string::npos) dropping = false;
  }
  return out.str();
}

HeadWorldConfig config(const std::string& xml = "") {
  HeadWorldConfig c;
  c.mjcf_xml = xml;
  c.width = c.height = 48;
  return c;
}

// Mean of channel c over the image's top third (the wall, at zero pitch).
double top_mean(const Image& im, int c) {
  double s = 0;
  for (int y = 0; y < im.height / 3; ++y)
    for (int x = 0; x < im.width; ++x) s += im.pixel(x, y)[c];
  return s / (im.height / 3 * im.width);
}

double top_variance(const Image& im) {
  const double m = top_mean(im, 1);
  double s = 0;
  for (int y = 0; y < im.height / 3; ++y)
    for (int x = 0; x < im.width; ++x) s += std::pow(im.pixel(x, y)[1] - m, 2);
  return s / (im.height / 3 * im.width);
}

TEST(TexturedScene, PlainRoomRendersExactlyAsWithoutTheRoomAssets) {
  const std::string stripped = mjcf_without_room_assets();
  ASSERT_EQ(stripped.find("name=\"room_"), std::string::npos);
  ASSERT_NE(anv1::head_world_builtin_mjcf().find("name=\"room_"), std::string::npos);
  ASSERT_NE(stripped.find("mat_noise"), std::string::npos);
  HeadWorld with(config()), without(config(stripped));
  SceneLook look;
  look.backdrop_rgb = {0.3, 0.6, 0.5};
  look.light_azimuth = 1.1;
  look.floor_rgb = {0.9, 0.1, 0.1};  // unused: the floor keeps the MJCF's colour without a floor pattern
  for (auto* w : {&with, &without}) {
    w->reset(anv1::StartSide::Left, 5);
    w->set_look(look);
  }
  for (double yaw : {0.0, 0.6, -1.0}) {
    with.set_pose(yaw, 0.2);
    without.set_pose(yaw, 0.2);
    EXPECT_EQ(with.render().data, without.render().data) << yaw;
  }
  // Without a floor pattern the floor keeps the MJCF's colour, whatever floor_rgb says.
  with.set_pose(0.0, 0.5);
  const Image red_floor = with.render();
  SceneLook default_floor = look;
  default_floor.floor_rgb = SceneLook{}.floor_rgb;
  with.set_look(default_floor);
  EXPECT_EQ(with.render().data, red_floor.data);
}

TEST(TexturedScene, EveryPatternShowsOnTheWalls) {
  HeadWorld w(config());
  w.set_pose(0.0, -0.3);  // looking up at the front wall
  SceneLook look;
  w.set_look(look);
  const Image plain = w.render();
  for (int t = 1; t < anv1::kNumSurfaceTextures; ++t) {
    look.backdrop_texture = static_cast<SurfaceTexture>(t);
    w.set_look(look);
    const Image im = w.render();
    EXPECT_NE(im.data, plain.data) << anv1::surface_texture_name(look.backdrop_texture);
    // A pattern, not a shade: the wall's pixels vary (gradient varies slowest).
    EXPECT_GT(top_variance(im), top_variance(plain) + 1.0) << anv1::surface_texture_name(look.backdrop_texture);
  }
  // The pattern repeats more often with a larger repeat: another picture.
  look.backdrop_texture = SurfaceTexture::Bricks;
  w.set_look(look);
  const Image bricks = w.render();
  look.texture_repeat = 3.0;
  w.set_look(look);
  EXPECT_NE(w.render().data, bricks.data);
}

TEST(TexturedScene, FloorAndTablePatternsAndLightColour) {
  HeadWorld w(config());
  w.set_pose(0.0, 0.5);  // looking down at the table and floor
  SceneLook look;
  w.set_look(look);
  const Image plain = w.render();
  look.table_texture = SurfaceTexture::Wood;
  w.set_look(look);
  const Image table = w.render();
  EXPECT_NE(table.data, plain.data);
  look.floor_texture = SurfaceTexture::Checker;
  w.set_look(look);
  EXPECT_NE(w.render().data, table.data);
  // A reddish key light: the wall turns redder relative to green.
  SceneLook white, red;
  red.light_rgb = {1.0, 0.5, 0.5};
  w.set_pose(0.0, -0.3);
  w.set_look(white);
  const Image a = w.render();
  w.set_look(red);
  const Image b = w.render();
  EXPECT_GT(top_mean(b, 0) / top_mean(b, 1), top_mean(a, 0) / top_mean(a, 1) + 0.1);
}

TEST(TexturedScene, ClutterIsDrawnButNeverCounted) {
  HeadWorld w(config());
  w.reset(anv1::StartSide::Center, 3);
  const auto truth = w.ground_truth();
  const bool collides = w.object_collides();
  SceneLook look;
  w.set_look(look);
  const Image before = w.render();
  for (ClutterShape s : {ClutterShape::Box, ClutterShape::Cylinder, ClutterShape::Capsule, ClutterShape::Ellipsoid}) {
    ClutterSpec c;
    c.shape = s;
    c.half_size = {0.1, 0.1, 0.3};
    c.position = {1.45, 0.15, 0.3};
    c.rgb = {0.2, 0.2, 0.2};
    look.clutter = {c};
    w.set_look(look);
    EXPECT_NE(w.render().data, before.data) << anv1::clutter_shape_name(s);
    EXPECT_EQ(w.ground_truth()->cell, truth->cell);
    EXPECT_EQ(w.object_collides(), collides);
  }
}

TEST(TexturedScene, LookChecksNameTheNewFields) {
  SceneLook look;
  look.texture_repeat = 10;
  try {
    look.validate();
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "SceneLook.texture_repeat must be in [0.25, 8], got 10");
  }
  look = SceneLook{};
  look.clutter.resize(anv1::kMaxClutter + 1);
  EXPECT_THROW(look.validate(), anv1::ConfigError);
  look = SceneLook{};
  look.clutter.resize(1);
  look.clutter[0].half_size[2] = 0.0;
  try {
    look.validate();
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "SceneLook.clutter[0].half_size[2] must be in [0.005, 1], got 0");
  }
  look = SceneLook{};
  look.floor_texture = static_cast<SurfaceTexture>(12);
  EXPECT_THROW(look.validate(), anv1::ConfigError);
}

TEST(TexturedScene, AMissingRoomMaterialIsAnError) {
  HeadWorld w(config(mjcf_without_room_assets()));
  SceneLook look;
  look.backdrop_texture = SurfaceTexture::Checker;
  w.set_look(look);
  EXPECT_THROW(w.render(), anv1::MujocoError);
}

}  // namespace
