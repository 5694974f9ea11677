// Serves the installed simulated NAO over its kinematic backend on loopback and drives it through the
// installed NAOqi client: the simulator sets the scene, and two head steps left centre the object.
#include <anv1/nao/nao_head.hpp>
#include <anv1/nao_sim/sim.hpp>
#include <cstdio>

int main() {
  anv1::nao::KinematicBackend backend;
  anv1::nao::SimServerConfig config;
  config.listen = "tcp://127.0.0.1:0";  // a free port
  anv1::nao::SimServer server(backend, config);
  server.start();
  anv1::nao::NaoHeadConfig head_config;
  head_config.yaw_increment = 0.2;
  head_config.fraction_max_speed = 0.5;
  anv1::nao::NaoHead head(server.url(), head_config);
  head.reset(anv1::StartSide::Left, 30);  // the disc at +0.35 rad, left of the view
  const anv1::Cell before = head.ground_truth()->cell;
  head.apply(anv1::HeadCommand::MoveLeft);
  head.apply(anv1::HeadCommand::MoveLeft);
  const anv1::Cell after = head.ground_truth()->cell;
  std::printf("anv1::nao_sim alone: served on %s; the object %s before, %s after two steps left (yaw %.2f)\n",
              server.url().c_str(), anv1::cell_name(static_cast<int>(before)).c_str(),
              anv1::cell_name(static_cast<int>(after)).c_str(), head.yaw());
  return before == anv1::Cell::Left && after == anv1::Cell::Center ? 0 : 1;
}
