// The simulated NAO over the MuJoCo head world: the C++ client drives HeadWorld through the qi
// protocol, as `anv1 nao sim` serves it.
#include <gtest/gtest.h>

#include <cmath>

#include "anv1/core/nao_spec.hpp"

#include "anv1/nao/nao_head.hpp"
#include "anv1/nao_sim/head_world_backend.hpp"
#include "anv1/nao_sim/sim_server.hpp"
#include "support/loopback_sim.hpp"

using namespace anv1::nao;

TEST(HeadWorldSim, TheDefaultConfigIsTheNaoSpec) {
  namespace spec = anv1::nao_spec;
  const anv1::HeadWorldConfig w = HeadWorldBackend::default_config();
  EXPECT_EQ(w.width, spec::kTopCameraWidth);
  EXPECT_EQ(w.height, spec::kTopCameraHeight);
  EXPECT_EQ(w.fovy_deg, spec::kTopCameraVerticalFovDeg);
  EXPECT_EQ(w.yaw_min, spec::kHeadYawMin);
  EXPECT_EQ(w.yaw_max, spec::kHeadYawMax);
  EXPECT_EQ(w.pitch_min, spec::kHeadPitchMin);
  EXPECT_EQ(w.pitch_max, spec::kHeadPitchMax);
  EXPECT_EQ(w.max_speed, spec::kHeadYawMaxVelocity);
}

TEST(HeadWorldSim, NaoHeadCentresTheObjectThroughTheProtocol) {
  auto cfg = HeadWorldBackend::default_config();
  cfg.width = 320;  // cheaper than VGA for a test; the geometry (4:3, the spec's vertical FOV) is the same
  cfg.height = 240;
  HeadWorldBackend backend(cfg);
  SimServer server(backend, anv1::test::loopback());
  server.start();
  NaoHeadConfig hc;
  hc.camera.resolution = Resolution::QQVGA;  // 160x120, box-filtered from 320x240
  hc.fraction_max_speed = 0.5;
  hc.settle_tolerance = 0.01;
  NaoHead head(server.url(), hc);
  ASSERT_TRUE(head.simulated());
  head.reset(anv1::StartSide::Left, 7);
  auto g = head.ground_truth();
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(anv1::cell_column(g->cell), 0) << "object should start in the left column";
  anv1::Image img = head.observe();
  EXPECT_EQ(img.width, 160);
  EXPECT_EQ(img.height, 120);
  // Move left (positive yaw) until the object is in the centre column: bounded number of moves.
  int moves = 0;
  while (anv1::cell_column(head.ground_truth()->cell) != 1 && moves < 8) {
    const double before = head.yaw();
    head.apply(anv1::HeadCommand::MoveLeft);
    EXPECT_NEAR(head.yaw() - before, hc.yaw_increment, 0.02);  // settled before apply returned
    ++moves;
  }
  EXPECT_EQ(anv1::cell_column(head.ground_truth()->cell), 1) << "after " << moves << " moves";
  EXPECT_GE(moves, 1);
}

TEST(HeadWorldSim, HeadPitchMovesTheSimulatedCameraThroughTheProtocol) {
  // `nao sim` used to store HeadPitch without rendering it: now setAngles("HeadPitch") moves the
  // MuJoCo head, so the frame, the ground truth and the sensed angle all follow.
  auto cfg = HeadWorldBackend::default_config();
  cfg.width = 320;
  cfg.height = 240;
  HeadWorldBackend backend(cfg);
  SimServer server(backend, anv1::test::loopback());
  server.start();
  NaoHeadConfig hc;
  hc.camera.resolution = Resolution::QQVGA;
  hc.fraction_max_speed = 0.5;
  hc.settle_tolerance = 0.01;
  hc.control_pitch = true;
  hc.pitch_increment = 15.0 * M_PI / 180.0;
  NaoHead head(server.url(), hc);
  ASSERT_TRUE(head.pitch_limits().has_value());
  EXPECT_NEAR(head.pitch_limits()->min, anv1::nao_spec::kHeadPitchMin, 1e-6);
  EXPECT_NEAR(head.pitch_limits()->max, anv1::nao_spec::kHeadPitchMax, 1e-6);
  head.reset(anv1::StartSide::Top, 3);
  auto g0 = head.ground_truth();
  ASSERT_TRUE(g0.has_value());
  EXPECT_EQ(g0->cell, anv1::Cell::TopCenter);
  const anv1::Image before = head.observe();
  const double p0 = head.pitch();
  head.apply(anv1::HeadCommand::MoveUp);
  EXPECT_NEAR(head.pitch() - p0, -hc.pitch_increment, 0.02);  // NAO: up is the smaller angle
  EXPECT_NEAR(backend.world().pitch(), head.pitch(), 1e-4);
  auto g1 = head.ground_truth();
  EXPECT_GT(g1->v, g0->v + 0.15);  // the object moved down in the image
  EXPECT_EQ(g1->cell, anv1::Cell::Center);
  const anv1::Image after = head.observe();
  ASSERT_EQ(after.data.size(), before.data.size());
  EXPECT_NE(after.data, before.data) << "the frame did not follow HeadPitch";
  head.apply(anv1::HeadCommand::MoveDown);  // back to level: the object rises to the top row again
  EXPECT_NEAR(head.pitch(), p0, 0.02);
  EXPECT_EQ(head.ground_truth()->cell, anv1::Cell::TopCenter);
}

TEST(HeadWorldSim, AOneDofNaoHeadRefusesPitchCommands) {
  auto cfg = HeadWorldBackend::default_config();
  cfg.width = 160;
  cfg.height = 120;
  HeadWorldBackend backend(cfg);
  SimServer server(backend, anv1::test::loopback());
  server.start();
  NaoHeadConfig hc;
  hc.camera.resolution = Resolution::QQVGA;
  NaoHead head(server.url(), hc);
  EXPECT_FALSE(head.pitch_limits().has_value());
  EXPECT_THROW(head.apply(anv1::HeadCommand::MoveUp), std::invalid_argument);
}
