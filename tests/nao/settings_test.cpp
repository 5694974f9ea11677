// The settings of the client and the simulator validate themselves in the one vocabulary:
// ConfigError("<Struct>.<field> must be <requirement>, got <value>").
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "anv1/core/validate.hpp"
#include "anv1/nao/camera.hpp"
#include "anv1/nao/nao_head.hpp"
#include "anv1/nao/session_options.hpp"
#include "anv1/nao_sim/kinematic_backend.hpp"
#include "anv1/nao_sim/sim_server.hpp"

using namespace anv1::nao;
using namespace std::chrono_literals;

namespace {

// The message `check` throws as a ConfigError ("" and a test failure when it throws nothing).
std::string config_error(const std::function<void()>& check) {
  try {
    check();
  } catch (const anv1::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

}  // namespace

TEST(Settings, DefaultsAreValid) {
  EXPECT_NO_THROW(SessionOptions{}.validate());
  EXPECT_NO_THROW(CameraSettings{}.validate());
  EXPECT_NO_THROW(NaoHeadConfig{}.validate());
  EXPECT_NO_THROW(SimServerConfig{}.validate());
}

TEST(Settings, CameraSettingsNameTheField) {
  CameraSettings c;
  c.name.clear();
  EXPECT_EQ(config_error([&] { c.validate(); }), "CameraSettings.name must be non-empty, got an empty name");
  c = CameraSettings{};
  c.camera = 2;
  EXPECT_EQ(config_error([&] { c.validate(); }), "CameraSettings.camera must be 0 (top) or 1 (bottom), got 2");
  c = CameraSettings{};
  c.resolution = static_cast<Resolution>(3);
  EXPECT_EQ(config_error([&] { c.validate(); }),
            "CameraSettings.resolution must be 8 (40x30), 7 (80x60), 0 (160x120), 1 (320x240) or 2 (640x480), got 3");
  c = CameraSettings{};
  c.color_space = static_cast<ColorSpace>(12);
  EXPECT_EQ(config_error([&] { c.validate(); }),
            "CameraSettings.color_space must be 0 (Y), 9 (YUV422), 11 (RGB) or 13 (BGR), got 12");
  c = CameraSettings{};
  c.fps = 31;
  EXPECT_EQ(config_error([&] { c.validate(); }), "CameraSettings.fps must be in 1..30, got 31");
}

TEST(Settings, NaoHeadConfigNamesTheFieldAndItsNestedSettings) {
  NaoHeadConfig c;
  c.fraction_max_speed = 0.0;
  EXPECT_EQ(config_error([&] { c.validate(); }), "NaoHeadConfig.fraction_max_speed must be in (0, 1], got 0");
  c = NaoHeadConfig{};
  c.camera.resolution = static_cast<Resolution>(3);
  EXPECT_EQ(config_error([&] { c.validate(); }),
            "NaoHeadConfig.camera.resolution must be 8 (40x30), 7 (80x60), 0 (160x120), 1 (320x240) or 2 (640x480), "
            "got 3");
  c = NaoHeadConfig{};
  c.session.call_timeout = 0ms;
  EXPECT_EQ(config_error([&] { c.validate(); }), "NaoHeadConfig.session.call_timeout must be in 1..600000 ms, got 0 ms");
  c = NaoHeadConfig{};
  c.joint.clear();
  EXPECT_EQ(config_error([&] { c.validate(); }), "NaoHeadConfig.joint must be a joint name, got an empty name");
  c = NaoHeadConfig{};
  c.yaw_increment = 1.5;
  EXPECT_EQ(config_error([&] { c.validate(); }), "NaoHeadConfig.yaw_increment must be in (0, 1], got 1.5");
  c = NaoHeadConfig{};
  c.stiffness = -1.0;
  EXPECT_EQ(config_error([&] { c.validate(); }), "NaoHeadConfig.stiffness must be in (0, 1], got -1");
  c = NaoHeadConfig{};
  c.start_yaw = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(config_error([&] { c.validate(); }), "NaoHeadConfig.start_yaw must be in [-3.2, 3.2], got nan");
  c = NaoHeadConfig{};
  c.settle_tolerance = 0.6;
  EXPECT_EQ(config_error([&] { c.validate(); }), "NaoHeadConfig.settle_tolerance must be in (0, 0.5], got 0.6");
  c = NaoHeadConfig{};
  c.settle_timeout = 60001ms;
  EXPECT_EQ(config_error([&] { c.validate(); }), "NaoHeadConfig.settle_timeout must be in 1..60000 ms, got 60001 ms");
  c = NaoHeadConfig{};
  c.poll_interval = 0ms;
  EXPECT_EQ(config_error([&] { c.validate(); }), "NaoHeadConfig.poll_interval must be in 1..1000 ms, got 0 ms");
  // The constructor validates before it connects anywhere.
  c = NaoHeadConfig{};
  c.poll_interval = 0ms;
  EXPECT_THROW(NaoHead("tcp://127.0.0.1:1", c), anv1::ConfigError);
}

TEST(Settings, SimServerConfigNamesTheField) {
  SimServerConfig s;
  s.max_clients = 0;
  EXPECT_EQ(config_error([&] { s.validate(); }), "SimServerConfig.max_clients must be in 1..1024, got 0");
  s = SimServerConfig{};
  s.listen = "http://127.0.0.1:9559";
  EXPECT_EQ(config_error([&] { s.validate(); }),
            "SimServerConfig.listen must be a URL tcp://host:port or tcps://host:port, got 'http://127.0.0.1:9559'");
  s = SimServerConfig{};
  s.max_message_bytes = 1023;
  EXPECT_EQ(config_error([&] { s.validate(); }), "SimServerConfig.max_message_bytes must be in 1024..1073741824, got 1023");
  s = SimServerConfig{};
  s.write_timeout = 0ms;
  EXPECT_EQ(config_error([&] { s.validate(); }), "SimServerConfig.write_timeout must be in 1..60000 ms, got 0 ms");
  s = SimServerConfig{};
  s.max_advance = 0.0;
  EXPECT_EQ(config_error([&] { s.validate(); }), "SimServerConfig.max_advance must be in (0, 10], got 0");
  s = SimServerConfig{};
  s.time_scale = 1001.0;
  EXPECT_EQ(config_error([&] { s.validate(); }), "SimServerConfig.time_scale must be in (0, 1000], got 1001");
  s = SimServerConfig{};
  s.max_subscribers = 65;
  EXPECT_EQ(config_error([&] { s.validate(); }), "SimServerConfig.max_subscribers must be in 1..64, got 65");
  // The server validates before it binds.
  KinematicBackend backend;
  s = SimServerConfig{};
  s.listen = "tcp://127.0.0.1:0";
  s.time_scale = 0.0;
  EXPECT_THROW(SimServer(backend, s), anv1::ConfigError);
}

TEST(Settings, KinematicBackendLimitsMustBeOrdered) {
  EXPECT_EQ(config_error([] { KinematicBackend(0.0, {1.0, -1.0}); }),
            "KinematicBackend.limits must be min < max, got 1, -1");
}
