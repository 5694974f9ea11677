// The MuJoCo head world: loading and errors, rendering, projection and labels, head motion.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "anv1/env/head_world.hpp"
#include "anv1/core/binary.hpp"
#include "anv1/core/files.hpp"
#include "anv1/core/nao_spec.hpp"

namespace {

using anv1::Cell;
using anv1::HeadCommand;
using anv1::HeadWorld;
using anv1::HeadWorldConfig;
using anv1::Image;
using anv1::ObjectShape;
using anv1::ObjectSpec;

constexpr double kPi = 3.14159265358979323846;
constexpr double kYawMax = anv1::nao_spec::kHeadYawMax;  // the default command clamp
// Recorded from a known-good render (see GoldenRenderOfAFixedScene).
constexpr double GOLDEN_R = 188.42, GOLDEN_G = 175.39, GOLDEN_B = 172.49, GOLDEN_PIXELS = 144;
constexpr double GOLDEN_TOP = 206.43, GOLDEN_BOTTOM = 135.32;  // mean grey of the top and bottom thirds

// A small scene with everything the library looks up: head on two hinges, camera, object, a table
// and one wall. The camera sits at (0, 0, 0.5) looking along +x.
const char* kSmallMjcf = R"(
<mujoco model="small">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <statistic extent="2" center="0.5 0 0.5"/>
  <visual><map znear="0.01" zfar="20"/></visual>
  <asset>
    <texture name="tex_checker" type="cube" builtin="checker" width="16" height="16" rgb1="1 1 1" rgb2="0.3 0.3 0.3"/>
    <material name="mat_checker" texture="tex_checker"/>
    <material name="mat_gradient" texture="tex_checker"/>
    <material name="mat_noise" texture="tex_checker"/>
  </asset>
  <default><geom contype="0" conaffinity="0"/><joint damping="0.45" armature="0.003"/></default>
  <worldbody>
    <light name="key" directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="backdrop_wall" type="box" pos="2 0 1" size="0.02 3 2" rgba="0.8 0.8 0.8 1"/>
    <geom name="table_top" type="box" pos="0.8 0 0.1" size="0.3 0.5 0.01" rgba="0.5 0.4 0.3 1"/>
    <body name="neck" pos="0 0 0.5">
      <joint name="HeadYaw" type="hinge" axis="0 0 1" limited="true" range="-2.0857 2.0857"/>
      <inertial pos="0 0 0" mass="0.08" diaginertia="0.0001 0.0001 0.0001"/>
      <body name="head">
        <joint name="HeadPitch" type="hinge" axis="0 1 0" limited="true" range="-0.672 0.515"/>
        <inertial pos="0 0 0" mass="0.6" diaginertia="0.0026 0.0025 0.0016"/>
        <camera name="CameraTop" pos="0 0 0" xyaxes="0 -1 0 0 0 1" fovy="47.6"/>
      </body>
    </body>
    <body name="object_body" mocap="true" pos="1 0 0.5">
      <geom name="object" type="box" size="0.04 0.04 0.04" rgba="1 0 0 1"/>
    </body>
  </worldbody>
  <actuator>
    <position name="HeadYaw_pos" joint="HeadYaw" kp="12" ctrllimited="true" ctrlrange="-2.0857 2.0857"/>
    <position name="HeadPitch_pos" joint="HeadPitch" kp="12" ctrllimited="true" ctrlrange="-0.672 0.515"/>
  </actuator>
</mujoco>
)";

HeadWorldConfig small_config(int w = 64, int h = 64) {
  HeadWorldConfig c;
  c.mjcf_xml = kSmallMjcf;
  c.width = w;
  c.height = h;
  return c;
}

ObjectSpec red_box(double x, double y, double z, double half = 0.03) {
  ObjectSpec o;
  o.shape = ObjectShape::Box;
  o.half_size = {half, half, half};
  o.position = {x, y, z};
  o.rgb = {1.0, 0.0, 0.0};
  return o;
}

// The object's pixels: where the image differs from the same scene without the object.
struct Blob {
  long pixels = 0;
  double u = 0, v = 0;  // centroid, normalised
};

Blob object_blob(HeadWorld& w) {
  const Image with = w.render();
  ObjectSpec o = w.object();
  ObjectSpec hidden = o;
  hidden.visible = false;
  w.place_object(hidden);
  const Image without = w.render();
  w.place_object(o);
  Blob b;
  double su = 0, sv = 0;
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x) {
      const auto* p = with.pixel(x, y);
      const auto* q = without.pixel(x, y);
      if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 30) {
        ++b.pixels;
        su += x + 0.5;
        sv += y + 0.5;
      }
    }
  if (b.pixels > 0) {
    b.u = su / b.pixels / with.width;
    b.v = sv / b.pixels / with.height;
  }
  return b;
}

std::uint64_t image_hash(const Image& im) { return anv1::fnv1a64(im.data.data(), im.data.size()); }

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
  // The free function (kept for older callers) is the member.
  c = {};
  c.width = 4;
  EXPECT_THROW(anv1::validate(c), anv1::ConfigError);
  EXPECT_NO_THROW(anv1::validate(HeadWorldConfig{}));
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

TEST(HeadWorld, ResetTurnsASignToFaceTheCamera) {
  HeadWorldConfig c = small_config();
  ObjectSpec sign = red_box(1, 0, 0.5);
  sign.shape = ObjectShape::Sign;
  sign.half_size = {0.004, 0.05, 0.04};
  c.object = sign;
  HeadWorld w(c);
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    w.reset(anv1::StartSide::Right, seed);
    const auto& o = w.object();
    const auto cam = w.camera_position();
    const double facing = std::atan2(o.position[1] - cam[1], o.position[0] - cam[0]);
    EXPECT_LE(std::fabs(std::remainder(o.yaw - facing, 2 * kPi)), 0.3 + 1e-9);
    EXPECT_EQ(o.shape, ObjectShape::Sign);
    EXPECT_EQ(o.half_size, sign.half_size);  // the configured object, only moved
  }
}

// ------------------------------------------------------------------------------------- projection

TEST(HeadWorld, LabelsAgreeWithTheProjectionOfHandPlacedObjects) {
  // Camera at (0, 0, 0.5) looking along +x, the default fovy (the NAO top camera's) on a square
  // image: an object at (x, y, z) projects to u = 0.5 - y / x / (2 tan(fovy/2)),
  // v = 0.5 - (z - 0.5) / x / (2 tan(fovy/2)).
  HeadWorld w(small_config(96, 96));
  ASSERT_EQ(w.config().fovy_deg, anv1::nao_spec::kTopCameraVerticalFovDeg);
  const double t = std::tan(anv1::nao_spec::kTopCameraVerticalFovDeg * kPi / 360.0);
  const double x = 1.0;
  int checked = 0;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      const double u = (col + 0.5) / 3.0, v = (row + 0.5) / 3.0;
      const double y = -(u - 0.5) * 2.0 * t * x, z = 0.5 - (v - 0.5) * 2.0 * t * x;
      w.place_object(red_box(x, y, z, 0.025));
      const auto g = w.ground_truth();
      ASSERT_TRUE(g.has_value());
      EXPECT_EQ(g->cell, anv1::cell_at(col, row)) << "col " << col << " row " << row;
      EXPECT_NEAR(g->u, u, 1e-9);
      EXPECT_NEAR(g->v, v, 1e-9);
      EXPECT_NEAR(g->bearing, std::atan2(y, x), 1e-9);
      // The rendered object is where the label says (within a pixel).
      const Blob b = object_blob(w);
      ASSERT_GT(b.pixels, 10);
      EXPECT_NEAR(b.u, u, 1.0 / 96) << "col " << col << " row " << row;
      EXPECT_NEAR(b.v, v, 1.0 / 96) << "col " << col << " row " << row;
      ++checked;
    }
  EXPECT_EQ(checked, 9);
  // Beside the view and behind the head: no cell, nothing drawn.
  for (const auto& pos : {std::array<double, 3>{1.0, 1.0, 0.5}, std::array<double, 3>{-1.0, 0.0, 0.5}}) {
    w.place_object(red_box(pos[0], pos[1], pos[2], 0.025));
    EXPECT_EQ(w.ground_truth()->cell, Cell::None);
    EXPECT_TRUE(w.project_object().fully_out_of_view);
    EXPECT_EQ(object_blob(w).pixels, 0);
  }
}

TEST(HeadWorld, LabelsFollowTheAspectRatio) {
  // 4:3 image: the horizontal field of view widens to the NAO top camera's.
  HeadWorld w(small_config(80, 60));
  const double tx = std::tan(anv1::nao_spec::kTopCameraVerticalFovDeg * kPi / 360.0) * 80.0 / 60.0;
  EXPECT_NEAR(2.0 * std::atan(tx) * 180.0 / kPi, anv1::nao_spec::kTopCameraHorizontalFovDeg, 0.01);
  const double u = 0.9;
  w.place_object(red_box(1.0, -(u - 0.5) * 2.0 * tx, 0.5, 0.02));
  EXPECT_NEAR(w.ground_truth()->u, u, 1e-9);
  EXPECT_EQ(w.ground_truth()->cell, Cell::Right);
  EXPECT_NEAR(object_blob(w).u, u, 1.5 / 80);
}

TEST(HeadWorld, UnprojectInvertsProject) {
  HeadWorld w(small_config());
  w.set_pose(0.4, -0.2);
  const auto p = w.unproject(0.2, 0.7, 0.8);
  const auto g = w.project(p);
  EXPECT_NEAR(g.u, 0.2, 1e-9);
  EXPECT_NEAR(g.v, 0.7, 1e-9);
}

TEST(HeadWorld, CameraQueriesAreTheCameraGeometryOfItsPose) {
  // Labels, placement and the pure camera functions agree: the world adds only its pose and lens.
  HeadWorld w(small_config(80, 60));
  w.set_pose(0.3, 0.1);
  const anv1::CameraPose pose = w.camera_pose();
  const anv1::CameraLens lens = w.camera_lens();
  EXPECT_EQ(pose.position, w.camera_position());
  const auto expect_lens = anv1::CameraLens::from_fovy(w.config().fovy_deg, 80, 60);
  EXPECT_EQ(lens.tan_half_fovx, expect_lens.tan_half_fovx);
  EXPECT_EQ(lens.tan_half_fovy, expect_lens.tan_half_fovy);
  const std::array<double, 3> p{1.0, 0.2, 0.4};
  const auto a = w.project(p), b = anv1::project_point(pose, lens, p);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.cell, b.cell);
  EXPECT_EQ(a.bearing, b.bearing);
  EXPECT_EQ(w.unproject(0.3, 0.6, 0.9), anv1::unproject_point(pose, lens, 0.3, 0.6, 0.9));
  ObjectSpec o = red_box(1.0, 0.3, 0.45, 0.04);
  o.yaw = 0.5;
  w.place_object(o);
  const auto po = w.project_object();
  const auto pb = anv1::project_box(pose, lens, o.position, anv1::object_box_corners(o));
  EXPECT_EQ(po.u_min, pb.u_min);
  EXPECT_EQ(po.u_max, pb.u_max);
  EXPECT_EQ(po.v_min, pb.v_min);
  EXPECT_EQ(po.v_max, pb.v_max);
  EXPECT_EQ(po.centre.cell, pb.centre.cell);
  EXPECT_EQ(po.fully_in_view, pb.fully_in_view);
  ASSERT_TRUE(po.fully_in_view);
  // A hidden object is out of view wherever it stands.
  o.visible = false;
  w.place_object(o);
  EXPECT_TRUE(w.project_object().fully_out_of_view);
  EXPECT_EQ(w.project_object().centre.cell, Cell::None);
  EXPECT_EQ(w.ground_truth()->cell, Cell::None);
}

TEST(HeadScene, TheObjectBoxHoldsEachShapeAndTurnsWithItsYaw) {
  ObjectSpec o = red_box(1.0, 2.0, 3.0);
  o.half_size = {0.05, 0.01, 0.02};
  o.shape = ObjectShape::Sphere;
  EXPECT_EQ(anv1::object_box_half_size(o), (std::array<double, 3>{0.05, 0.05, 0.05}));
  o.shape = ObjectShape::Cylinder;
  EXPECT_EQ(anv1::object_box_half_size(o), (std::array<double, 3>{0.05, 0.05, 0.02}));
  o.shape = ObjectShape::Sign;
  EXPECT_EQ(anv1::object_box_half_size(o), o.half_size);
  o.shape = ObjectShape::Box;
  o.half_size = {0.1, 0.02, 0.03};
  auto c = anv1::object_box_corners(o);
  EXPECT_NEAR(c[1][0], 1.1, 1e-15);  // corner 1: + local x, - local y, - local z
  EXPECT_NEAR(c[1][1], 1.98, 1e-15);
  EXPECT_NEAR(c[1][2], 2.97, 1e-15);
  EXPECT_NEAR(c[6][0], 0.9, 1e-15);  // corner 6: - x, + y, + z
  EXPECT_NEAR(c[6][1], 2.02, 1e-15);
  EXPECT_NEAR(c[6][2], 3.03, 1e-15);
  // A quarter turn swaps the box's extents along world x and y.
  o.yaw = kPi / 2;
  c = anv1::object_box_corners(o);
  for (const auto& p : c) {
    EXPECT_NEAR(std::fabs(p[0] - 1.0), 0.02, 1e-12);
    EXPECT_NEAR(std::fabs(p[1] - 2.0), 0.1, 1e-12);
  }
}

TEST(HeadWorld, ObjectMovesRightInTheImageWhenTheHeadTurnsLeft) {
  HeadWorld w(small_config());
  w.place_object(red_box(1.0, 0.0, 0.5));
  const double u0 = w.ground_truth()->u;
  const Blob b0 = object_blob(w);
  w.apply(HeadCommand::MoveLeft);  // yaw increases: the head turns to its left
  const double u1 = w.ground_truth()->u;
  const Blob b1 = object_blob(w);
  EXPECT_GT(u1, u0 + 0.1);
  EXPECT_GT(b1.u, b0.u + 0.1);
  EXPECT_NEAR(b1.u, u1, 1.5 / 64);
  EXPECT_LT(w.ground_truth()->bearing, 0.0);  // the object is now to the right
  w.apply(HeadCommand::MoveRight);
  w.apply(HeadCommand::MoveRight);
  EXPECT_LT(w.ground_truth()->u, u0 - 0.1);
  EXPECT_LT(object_blob(w).u, b0.u - 0.1);
}

TEST(HeadWorld, ResetPutsTheObjectInTheStartColumnOfTheMiddleRow) {
  for (const auto& scene : {std::string(kSmallMjcf), std::string()}) {
    HeadWorldConfig c = small_config();
    c.mjcf_xml = scene;
    HeadWorld w(c);
    for (std::uint64_t seed = 0; seed < 30; ++seed) {
      const Cell expect[3] = {Cell::Left, Cell::Center, Cell::Right};
      for (int s = 0; s < 3; ++s) {
        w.reset(static_cast<anv1::StartSide>(s), seed);
        EXPECT_EQ(w.ground_truth()->cell, expect[s]) << "seed " << seed << " side " << s;
        EXPECT_NEAR(w.yaw(), 0.0, 1e-12);
        EXPECT_TRUE(w.project_object().fully_in_view);
      }
    }
  }
}

TEST(HeadWorld, CenteringFromLeftTakesOneMoveLeft) {
  // The paper's protocol on the default scene: object left -> Move Left brings it to the centre.
  HeadWorld w;
  const double inc = w.config().yaw_increment;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    w.reset(anv1::StartSide::Left, seed);
    const double b0 = w.ground_truth()->bearing;
    w.apply(HeadCommand::MoveLeft);
    EXPECT_EQ(w.ground_truth()->cell, Cell::Center) << "seed " << seed;
    // The head turned by the increment, so the bearing dropped by it (the camera sits ahead of the
    // yaw axis, hence the small parallax allowance).
    EXPECT_NEAR(w.ground_truth()->bearing, b0 - inc, 0.02) << "seed " << seed;
    w.reset(anv1::StartSide::Right, seed);
    w.apply(HeadCommand::MoveRight);
    EXPECT_EQ(w.ground_truth()->cell, Cell::Center) << "seed " << seed;
    w.reset(anv1::StartSide::Center, seed);
    w.apply(HeadCommand::NoMovement);
    EXPECT_EQ(w.ground_truth()->cell, Cell::Center) << "seed " << seed;
  }
}

// ------------------------------------------------------------------------------------- motion

TEST(HeadWorld, MovesChangeTheYawByTheIncrementAndStopAtTheLimits) {
  HeadWorldConfig c = small_config();
  c.yaw_increment = 0.3;
  HeadWorld w(c);
  const double tol = c.settle_tolerance;
  double expect = 0.0;
  for (int i = 0; i < 10; ++i) {
    w.apply(HeadCommand::MoveLeft);
    expect = std::min(expect + 0.3, kYawMax);
    EXPECT_NEAR(w.yaw(), expect, 2 * tol) << "move " << i;
  }
  EXPECT_NEAR(w.yaw(), kYawMax, 2 * tol);
  EXPECT_LE(w.yaw_target(), kYawMax);
  const double at_limit = w.yaw();
  w.apply(HeadCommand::NoMovement);
  EXPECT_NEAR(w.yaw(), at_limit, 2 * tol);
  for (int i = 0; i < 20; ++i) w.apply(HeadCommand::MoveRight);
  EXPECT_NEAR(w.yaw(), -kYawMax, 2 * tol);
  w.apply(HeadCommand::MoveLeft);
  EXPECT_NEAR(w.yaw(), -kYawMax + 0.3, 2 * tol);
}

TEST(HeadWorld, ConfiguredLimitsClampCommands) {
  HeadWorldConfig c = small_config();
  c.yaw_min = -0.25;
  c.yaw_max = 0.25;
  HeadWorld w(c);
  w.apply(HeadCommand::MoveLeft);
  w.apply(HeadCommand::MoveLeft);
  EXPECT_NEAR(w.yaw(), 0.25, 2 * c.settle_tolerance);
  EXPECT_EQ(w.yaw_limits(), std::make_pair(-0.25, 0.25));
  w.set_yaw_target(-5.0);
  EXPECT_DOUBLE_EQ(w.yaw_target(), -0.25);
}

TEST(HeadWorld, SetYawTargetMovesAtTheRequestedSpeed) {
  HeadWorldConfig c = small_config();
  HeadWorld w(c);
  EXPECT_THROW(w.set_yaw_target(1.0, 0.0), anv1::ConfigError);
  EXPECT_THROW(w.set_yaw_target(1.0, 1.5), anv1::ConfigError);
  EXPECT_THROW(w.set_yaw_target(std::nan(""), 1.0), anv1::ConfigError);
  EXPECT_THROW(w.set_pitch_target(0.1, 2.0), anv1::ConfigError);
  EXPECT_THROW(w.step(-1.0), anv1::ConfigError);
  EXPECT_THROW(w.set_pose(0.0, std::nan("")), anv1::ConfigError);
  w.set_yaw_target(1.0, 0.1);  // 0.827 rad/s
  w.step(0.5);
  EXPECT_LT(w.yaw(), 0.1 * c.max_speed * 0.5 + 0.01);
  EXPECT_GT(w.yaw(), 0.1 * c.max_speed * 0.5 - 0.08);  // the servo lags its set point a little
  EXPECT_TRUE(w.settle());
  EXPECT_NEAR(w.yaw(), 1.0, c.settle_tolerance);
  const double t_slow = w.sim_time();
  w.set_yaw_target(0.0, 1.0);
  EXPECT_TRUE(w.settle());
  EXPECT_LT(w.sim_time() - t_slow, 0.5);  // 1 rad at 8.27 rad/s
  EXPECT_NEAR(w.yaw(), 0.0, c.settle_tolerance);
}

TEST(HeadWorld, PitchMovesTheViewUpAndDown) {
  HeadWorld w(small_config());
  w.place_object(red_box(1.0, 0.0, 0.5));
  w.set_pitch_target(0.3);  // positive pitch looks down: the object rises in the image
  ASSERT_TRUE(w.settle());
  EXPECT_NEAR(w.pitch(), 0.3, 0.003);
  EXPECT_LT(w.ground_truth()->v, 0.3);
  EXPECT_LT(object_blob(w).v, 0.3);
}

TEST(HeadWorld, SetPoseIsInstantAndClamped) {
  HeadWorld w(small_config());
  w.set_pose(5.0, -5.0);
  EXPECT_DOUBLE_EQ(w.yaw(), kYawMax);
  EXPECT_DOUBLE_EQ(w.pitch(), anv1::nao_spec::kHeadPitchMin);
  EXPECT_TRUE(w.settle());
}

TEST(HeadWorld, ObjectCollisionCoversTableWallAndFloor) {
  HeadWorld w(small_config());
  w.place_object(red_box(1.0, 0.0, 0.5));
  EXPECT_FALSE(w.object_collides());
  w.place_object(red_box(0.8, 0.0, 0.11));  // in the table top
  EXPECT_TRUE(w.object_collides());
  w.place_object(red_box(0.8, 0.0, 0.05));  // under the table
  EXPECT_TRUE(w.object_collides());
  w.place_object(red_box(1.99, 0.0, 0.5));  // in the wall
  EXPECT_TRUE(w.object_collides());
  w.place_object(red_box(0.2, 1.0, 0.01));  // through the floor
  EXPECT_TRUE(w.object_collides());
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
