// The MuJoCo head world behind the simulated NAO.
#include "anv1/nao/head_world_backend.hpp"

#include <stdexcept>

namespace anv1::nao {

HeadWorldConfig HeadWorldBackend::default_config() {
  HeadWorldConfig c;
  c.width = 640;
  c.height = 480;
  c.fovy_deg = 47.6;
  return c;
}

HeadWorldBackend::HeadWorldBackend(HeadWorldConfig config) : world_(std::make_unique<HeadWorld>(std::move(config))) {}
HeadWorldBackend::~HeadWorldBackend() = default;

double HeadWorldBackend::yaw() { return world_->yaw(); }
void HeadWorldBackend::set_yaw_target(double t, double f) { world_->set_yaw_target(t, f); }
void HeadWorldBackend::advance(double s) { world_->step(s); }
std::pair<double, double> HeadWorldBackend::yaw_limits() { return world_->yaw_limits(); }
double HeadWorldBackend::max_yaw_velocity() { return world_->config().max_speed; }
bool HeadWorldBackend::reset_scene(StartSide side, std::uint64_t seed) {
  world_->reset(side, seed);
  return true;
}
std::optional<GroundTruth> HeadWorldBackend::ground_truth() { return world_->ground_truth(); }

Image HeadWorldBackend::render(int width, int height) { return resize_image(world_->render(), width, height); }

Image resize_image(const Image& in, int width, int height) {
  if (in.width == width && in.height == height) return in;
  Image out(width, height, in.channels);
  const int c = in.channels;
  if (in.width % width == 0 && in.height % height == 0) {
    const int fx = in.width / width, fy = in.height / height, n = fx * fy;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        for (int k = 0; k < c; ++k) {
          int sum = 0;
          for (int dy = 0; dy < fy; ++dy)
            for (int dx = 0; dx < fx; ++dx) sum += in.pixel(x * fx + dx, y * fy + dy)[k];
          out.pixel(x, y)[k] = static_cast<std::uint8_t>((sum + n / 2) / n);
        }
    return out;
  }
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* s = in.pixel(x * in.width / width, y * in.height / height);
      for (int k = 0; k < c; ++k) out.pixel(x, y)[k] = s[k];
    }
  return out;
}

}  // namespace anv1::nao
