// The MuJoCo head world behind the simulated NAO.
#include "anv1/nao_sim/head_world_backend.hpp"

#include "anv1/core/nao_spec.hpp"
#include "anv1/imageio.hpp"

namespace anv1::nao {

HeadWorldConfig HeadWorldBackend::default_config() {
  HeadWorldConfig c;
  c.width = nao_spec::kTopCameraWidth;
  c.height = nao_spec::kTopCameraHeight;
  c.fovy_deg = nao_spec::kTopCameraVerticalFovDeg;
  c.yaw_min = nao_spec::kHeadYawMin;
  c.yaw_max = nao_spec::kHeadYawMax;
  c.pitch_min = nao_spec::kHeadPitchMin;
  c.pitch_max = nao_spec::kHeadPitchMax;
  c.max_speed = nao_spec::kHeadYawMaxVelocity;
  return c;
}

HeadWorldBackend::HeadWorldBackend(HeadWorldConfig config) : world_(std::make_unique<HeadWorld>(std::move(config))) {}
HeadWorldBackend::~HeadWorldBackend() = default;

double HeadWorldBackend::yaw() { return world_->yaw(); }
void HeadWorldBackend::set_yaw_target(double t, double f) { world_->set_yaw_target(t, f); }
double HeadWorldBackend::pitch() { return world_->pitch(); }
void HeadWorldBackend::set_pitch_target(double t, double f) { world_->set_pitch_target(t, f); }
void HeadWorldBackend::advance(double s) { world_->step(s); }
std::pair<double, double> HeadWorldBackend::yaw_limits() { return world_->yaw_limits(); }
double HeadWorldBackend::max_yaw_velocity() { return world_->config().max_speed; }
bool HeadWorldBackend::reset_scene(StartSide side, std::uint64_t seed) {
  world_->reset(side, seed);
  return true;
}
std::optional<GroundTruth> HeadWorldBackend::ground_truth() { return world_->ground_truth(); }
std::optional<double> HeadWorldBackend::object_azimuth() { return world_->object_azimuth(); }
bool HeadWorldBackend::set_object_azimuth(double rad) {
  world_->set_object_azimuth(rad);
  return true;
}

Image HeadWorldBackend::render(int width, int height) { return resize_area(world_->render(), width, height); }

}  // namespace anv1::nao
