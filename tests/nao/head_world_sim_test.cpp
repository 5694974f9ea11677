// The simulated NAO over the MuJoCo head world: the C++ client drives HeadWorld through the qi
// protocol, as `anv1 nao sim` serves it.
#include <gtest/gtest.h>

#include "anv1/nao/nao_head.hpp"
#include "anv1/nao_sim/head_world_backend.hpp"
#include "anv1/nao_sim/sim_server.hpp"

using namespace anv1::nao;

TEST(HeadWorldSim, NaoHeadCentresTheObjectThroughTheProtocol) {
  auto cfg = HeadWorldBackend::default_config();
  cfg.width = 320;  // cheaper than VGA for a test; the geometry (4:3, the spec's vertical FOV) is the same
  cfg.height = 240;
  HeadWorldBackend backend(cfg);
  SimServerConfig sc;
  sc.listen = "tcp://127.0.0.1:0";
  SimServer server(backend, sc);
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
