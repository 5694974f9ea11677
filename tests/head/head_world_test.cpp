// The MuJoCo head world: config checks, loading and MuJoCo errors, rendering.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <string>
#include <thread>

#include "anv1/core/files.hpp"
#include "head_test_scene.hpp"

namespace head_test {
namespace {

// Recorded from a known-good render (see GoldenRenderOfAFixedScene).
constexpr double GOLDEN_R = 188.42, GOLDEN_G = 175.39, GOLDEN_B = 172.49, GOLDEN_PIXELS = 144;
constexpr double GOLDEN_TOP = 206.43, GOLDEN_BOTTOM = 135.32;  // mean grey of the top and bottom thirds

// ------------------------------------------------------------------------------------- config

TEST(HeadWorldConfig, InvalidFieldsAreNamedWithTheirRange) {
  // "HeadWorldConfig.<field> must be <requirement>, got <value>", the object and look inside it
  // named by their path.
  auto expect_field = [](HeadWorldConfig c, const std::string& field, const std::string& requirement,
                         const std::string& got) {
    try {
      c.validate();
      FAIL() << "no error for " << field;
    } catch (const anv1::ConfigError& e) {
      EXPECT_EQ(e.field(), "HeadWorldConfig." + field) << e.what();
      EXPECT_EQ(e.requirement(), requirement) << e.what();
      EXPECT_EQ(e.got(), got) << e.what();
      EXPECT_EQ(std::string(e.what()), "HeadWorldConfig." + field + " must be " + requirement + ", got " + got);
    }
  };
  HeadWorldConfig c;
  c.width = 4;
  expect_field(c, "width", "in 8..1024", "4");
  c = {};
  c.height = 5000;
  expect_field(c, "height", "in 8..1024", "5000");
  c = {};
  c.yaw_increment = 0;
  expect_field(c, "yaw_increment", "in (0, 1]", "0");
  c = {};
  c.yaw_min = 1.0;
  c.yaw_max = 0.5;
  expect_field(c, "yaw_min", "< yaw_max (0.5)", "1");
  c = {};
  c.start_yaw = 3.0;
  expect_field(c, "start_yaw", "in [yaw_min, yaw_max] = [-2.0857, 2.0857]", "3");  // NAO's yaw range
  c = {};
  c.fovy_deg = 0.5;
  expect_field(c, "fovy_deg", "in (1, 170)", "0.5");
  c = {};
  c.settle_tolerance = 1.0;
  expect_field(c, "settle_tolerance", "in [1e-06, 0.1]", "1");
  c = {};
  c.move_speed_fraction = 1.5;
  expect_field(c, "move_speed_fraction", "in (0, 1]", "1.5");
  c = {};
  c.object = red_box(1, 0, 0.5);
  c.object->half_size[1] = 0.0;
  expect_field(c, "object.half_size[1]", "in [0.001, 1]", "0");
  c = {};
  c.look.backdrop_rgb[2] = 1.2;
  expect_field(c, "look.backdrop_rgb[2]", "in [0, 1]", "1.2");
  c = {};
  c.look.light_elevation = 0.0;
  expect_field(c, "look.light_elevation", "in (0, pi/2]", "0");
  EXPECT_NO_THROW(HeadWorldConfig{}.validate());
}

TEST(HeadWorldConfig, ObjectAndLookAloneNameTheirOwnType) {
  ObjectSpec o = red_box(1, 0, 0.5);
  o.rgb[0] = -0.1;
  try {
    o.validate();
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "ObjectSpec.rgb[0] must be in [0, 1], got -0.1");
  }
  o = red_box(1, 0, 0.5);
  o.position[2] = std::nan("");
  EXPECT_THROW(o.validate(), anv1::ConfigError);
  anv1::SceneLook look;
  look.ambient = 2.0;
  try {
    look.validate();
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "SceneLook.ambient must be in [0, 1], got 2");
  }
  EXPECT_NO_THROW(red_box(1, 0, 0.5).validate());
  EXPECT_NO_THROW(anv1::SceneLook{}.validate());
}

TEST(HeadWorldConfig, ConstructorValidates) {
  HeadWorldConfig c = small_config();
  c.width = 0;
  EXPECT_THROW(HeadWorld w(c), std::invalid_argument);
}

// ------------------------------------------------------------------------------------- loading

TEST(HeadModel, MalformedMjcfGivesMujocosMessage) {
  try {
    anv1::HeadModel::load("<mujoco><worldbody><body></mujoco>");
    FAIL();
  } catch (const anv1::MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot load the MJCF text"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("XML"), std::string::npos) << e.what();
  }
}

TEST(HeadModel, MissingRequiredNameIsNamed) {
  std::string xml = kSmallMjcf;
  xml.replace(xml.find("name=\"CameraTop\""), 16, "name=\"Elsewhere\"");
  try {
    anv1::HeadModel::load(xml);
    FAIL();
  } catch (const anv1::MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("'CameraTop'"), std::string::npos) << e.what();
  }
}

TEST(HeadModel, MissingFileIsNamed) {
  try {
    anv1::HeadModel::load("", "/nonexistent/scene.xml");
    FAIL();
  } catch (const anv1::MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.xml"), std::string::npos) << e.what();
  }
}

TEST(HeadModel, BuiltInSceneIsTheModelsFile) {
  EXPECT_EQ(anv1::head_world_builtin_mjcf(), anv1::read_file(std::string(ANV1_SOURCE_DIR) + "/models/head_world.xml"));
  auto m = anv1::HeadModel::load("");
  EXPECT_DOUBLE_EQ(m->joint_yaw_range().first, -2.0857);
  EXPECT_DOUBLE_EQ(m->joint_yaw_range().second, 2.0857);
  // The file path loads the same scene.
  auto f = anv1::HeadModel::load("", std::string(ANV1_SOURCE_DIR) + "/models/head_world.xml");
  EXPECT_DOUBLE_EQ(f->timestep(), m->timestep());
}

TEST(HeadWorld, UnknownObjectTypeIsAClearError) {
  try {
    anv1::parse_object_shape("cube");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object type 'cube'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(anv1::parse_object_shape("sign"), ObjectShape::Sign);
  HeadWorld w(small_config());
  ObjectSpec o = red_box(1, 0, 0.5);
  o.shape = static_cast<ObjectShape>(7);
  try {
    w.place_object(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "ObjectSpec.shape must be a known object type (0 box, 1 cylinder, 2 sphere, 3 sign), got 7");
  }
}

TEST(HeadWorld, MujocoErrorsAndWarningsBecomeExceptions) {
  HeadWorld w(small_config());
  // An error would otherwise wait for Enter and exit the process.
  EXPECT_THROW(mju_error("test error"), anv1::MujocoError);
  // A warning is raised by the next library call on this thread, and only once.
  mju_warning("test warning");
  try {
    w.step(0.01);
    FAIL();
  } catch (const anv1::MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("test warning"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(w.step(0.01));
}

// ------------------------------------------------------------------------------------- rendering

TEST(HeadWorld, RendersTheConfiguredSizeTopDown) {
  HeadWorld w(small_config(48, 32));
  const Image im = w.render();
  EXPECT_EQ(im.width, 48);
  EXPECT_EQ(im.height, 32);
  EXPECT_EQ(im.channels, 3);
  ASSERT_EQ(im.data.size(), 48u * 32u * 3u);
  // An object high in the view lands in the top rows of the image (rows are top-down).
  w.place_object(red_box(1.0, 0.0, 0.5 + 0.3));
  const Blob b = object_blob(w);
  ASSERT_GT(b.pixels, 0);
  EXPECT_LT(b.v, 1.0 / 3.0);
}

TEST(HeadWorld, GoldenRenderOfAFixedScene) {
  // The built-in scene, default look, a red box straight ahead: pixel statistics recorded from a
  // known-good build (llvmpipe). A change of camera, lighting, colours or flipping moves them.
  HeadWorldConfig c;
  c.object = red_box(0.75, 0.0, 0.50, 0.05);
  HeadWorld w(c);
  w.place_object(*c.object);
  const Image im = w.render();
  double mean[3] = {0, 0, 0};
  for (std::size_t i = 0; i < im.data.size(); ++i) mean[i % 3] += im.data[i];
  for (double& m : mean) m /= static_cast<double>(im.width * im.height);
  double band[2] = {0, 0};  // flipping the image swaps these
  for (int y = 0; y < im.height / 3; ++y)
    for (int x = 0; x < im.width; ++x)
      for (int k = 0; k < 3; ++k) {
        band[0] += im.pixel(x, y)[k];
        band[1] += im.pixel(x, im.height - 1 - y)[k];
      }
  for (double& m : band) m /= 3.0 * im.width * (im.height / 3);
  const Blob b = object_blob(w);
  std::printf("golden: mean %.2f %.2f %.2f, bands %.2f %.2f, object %ld px at (%.4f, %.4f)\n", mean[0], mean[1],
              mean[2], band[0], band[1], b.pixels, b.u, b.v);
  EXPECT_NEAR(band[0], GOLDEN_TOP, 2.0);
  EXPECT_NEAR(band[1], GOLDEN_BOTTOM, 2.0);
  EXPECT_NEAR(mean[0], GOLDEN_R, 2.0);
  EXPECT_NEAR(mean[1], GOLDEN_G, 2.0);
  EXPECT_NEAR(mean[2], GOLDEN_B, 2.0);
  EXPECT_NEAR(static_cast<double>(b.pixels), GOLDEN_PIXELS, 8.0);
  EXPECT_NEAR(b.u, 0.5, 0.01);
  EXPECT_NEAR(b.v, w.ground_truth()->v, 0.01);
  EXPECT_NEAR(w.ground_truth()->v, 0.5, 0.01);  // the camera is 0.50 m high
  // The top-left pixel is the backdrop, the bottom-centre pixel the table top.
  EXPECT_GT(im.pixel(0, 0)[2], 100);
  EXPECT_GT(im.pixel(32, 63)[0], im.pixel(32, 63)[2]);
}

TEST(HeadWorld, SameSeedGivesTheSameImageAndOtherSeedsDiffer) {
  HeadWorld a(small_config()), b(small_config());
  a.reset(anv1::StartSide::Left, 42);
  b.reset(anv1::StartSide::Left, 42);
  const Image ia = a.observe(), ib = b.observe();
  EXPECT_EQ(ia.data, ib.data);
  b.reset(anv1::StartSide::Left, 43);
  EXPECT_NE(image_hash(b.observe()), image_hash(ia));
  // Rendering twice changes nothing.
  EXPECT_EQ(a.observe().data, ia.data);
}

TEST(HeadWorld, SeveralWorldsOnOneThreadKeepTheirOwnImages) {
  HeadWorld a(small_config()), b(small_config());
  a.place_object(red_box(1.0, 0.2, 0.5));
  ObjectSpec blue = red_box(1.0, -0.2, 0.5);
  blue.rgb = {0, 0, 1};
  b.place_object(blue);
  const Image a1 = a.render(), b1 = b.render(), a2 = a.render(), b2 = b.render();
  EXPECT_EQ(a1.data, a2.data);
  EXPECT_EQ(b1.data, b2.data);
  EXPECT_NE(a1.data, b1.data);
}

TEST(HeadWorld, WorldsOnOtherThreadsRenderTheSameImages) {
  auto model = anv1::HeadModel::load(kSmallMjcf);
  auto render_at = [&](double y) {
    HeadWorld w(small_config(), model);
    w.place_object(red_box(1.0, y, 0.5));
    return w.render();
  };
  const Image ref0 = render_at(0.1), ref1 = render_at(-0.1);
  Image t0, t1;
  std::thread th0([&] { t0 = render_at(0.1); });
  std::thread th1([&] { t1 = render_at(-0.1); });
  th0.join();
  th1.join();
  EXPECT_EQ(t0.data, ref0.data);
  EXPECT_EQ(t1.data, ref1.data);
}

TEST(HeadWorld, AWorldBuiltOnOneThreadRendersOnAnother) {
  HeadWorld w(small_config());
  w.place_object(red_box(1.0, 0.1, 0.45));
  const Image here = w.render();
  Image there;
  std::thread t([&] { there = w.render(); });
  t.join();
  EXPECT_EQ(there.data, here.data);
  EXPECT_EQ(w.render().data, here.data);
}

TEST(HeadWorld, ShadowsAndAntialiasingChangeTheImage) {
  HeadWorldConfig c;
  c.object = red_box(0.75, 0.0, 0.5, 0.05);
  HeadWorld plain(c);
  c.antialias = true;
  HeadWorld aa(c);
  c.antialias = false;
  c.shadows = true;
  HeadWorld shadows(c);
  const Image p = plain.render();
  EXPECT_NE(p.data, aa.render().data);
  const Image s = shadows.render();
  EXPECT_NE(p.data, s.data);
  double sum_p = 0, sum_s = 0;  // a shadow only darkens
  for (std::size_t i = 0; i < p.data.size(); ++i) {
    sum_p += p.data[i];
    sum_s += s.data[i];
  }
  EXPECT_LT(sum_s, sum_p);
}

TEST(HeadWorld, LookSetsBackdropTableAndLight) {
  HeadWorld w(small_config());
  w.place_object(red_box(1.0, 0.0, 0.5));
  anv1::SceneLook look;
  look.backdrop_rgb = {0.1, 0.9, 0.1};
  w.set_look(look);
  const Image green = w.render();
  const auto* p = green.pixel(2, 2);  // the wall
  EXPECT_GT(p[1], p[0] + 40);
  EXPECT_GT(p[1], p[2] + 40);
  auto mean = [](const Image& im) {
    double m = 0;
    for (auto x : im.data) m += x;
    return m / static_cast<double>(im.data.size());
  };
  look.light_intensity = 0.2;
  w.set_look(look);
  const double dim = mean(w.render());
  look.light_intensity = 1.2;
  w.set_look(look);
  EXPECT_GT(mean(w.render()), dim + 10);
  look.light_elevation = 0.0;
  EXPECT_THROW(w.set_look(look), std::invalid_argument);
  EXPECT_DOUBLE_EQ(w.look().light_intensity, 1.2);  // a rejected look changes nothing
}

TEST(HeadWorld, LookRestylesOnlyTheKeyLightAndLeavesTheMjcfsOtherLights) {
  // A user's MJCF with a second light, dark by its author (no ambient, diffuse or specular): the look
  // restyled every non-head light, so the dark light lit the scene like the key. It must add nothing,
  // before (fill first) or after the key in the model, and the key must still follow the look.
  const std::string key = R"(<light name="key" directional="true" pos="0 0 3" dir="0 0 -1"/>)";
  const std::string fill =
      R"(<light name="fill" directional="true" pos="1 1 2" dir="0 -0.3 -1" ambient="0 0 0" diffuse="0 0 0" )"
      R"(specular="0 0 0"/>)";
  auto render_with = [&](const std::string& lights, double intensity) {
    HeadWorldConfig c = small_config();
    const std::size_t at = c.mjcf_xml.find(key);
    c.mjcf_xml.replace(at, key.size(), lights);
    HeadWorld w(c);
    w.place_object(red_box(1.0, 0.0, 0.5));
    anv1::SceneLook look;
    look.light_intensity = intensity;
    w.set_look(look);
    return w.render();
  };
  const Image alone = render_with(key, 0.7);
  EXPECT_EQ(render_with(key + fill, 0.7).data, alone.data);
  EXPECT_EQ(render_with(fill + key, 0.7).data, alone.data);
  EXPECT_NE(render_with(fill + key, 1.2).data, alone.data);  // the key itself is still restyled
}

TEST(HeadWorld, EveryShapeAndTextureRenders) {
  HeadWorld w(small_config());
  for (int s = 0; s < anv1::kNumObjectShapes; ++s)
    for (int t = 0; t < anv1::kNumObjectTextures; ++t) {
      ObjectSpec o = red_box(1.0, 0.0, 0.5, 0.06);
      o.shape = static_cast<ObjectShape>(s);
      o.texture = static_cast<anv1::ObjectTexture>(t);
      o.yaw = kPi;  // a sign faces the camera when turned to face it; its thin side otherwise
      o.half_size = {s == 3 ? 0.005 : 0.06, 0.06, 0.06};
      w.place_object(o);
      const Blob b = object_blob(w);
      EXPECT_GT(b.pixels, 50) << anv1::object_shape_name(o.shape) << " " << anv1::object_texture_name(o.texture);
      EXPECT_NEAR(b.u, 0.5, 0.03);
    }
}

}  // namespace
}  // namespace head_test
