#pragma once
/// \file The MuJoCo head world (anv1::HeadWorld) as the simulated NAO's backend: what
/// `anv1 nao sim` serves. It is anv1::nao_sim_mujoco, apart from anv1::nao_sim, so that serving the
/// kinematic backend links no MuJoCo. The world renders at the NAO top camera's VGA geometry
/// (nao_spec: 640x480, 47.64 deg vertical); smaller NAOqi resolutions are box-filtered down from it,
/// as the robot's ISP does.

#include <memory>

#include "anv1/env/head_world.hpp"
#include "anv1/nao_sim/sim_backend.hpp"

namespace anv1::nao {

/// SimBackend over a HeadWorld. Used from one thread at a time (the server's).
class HeadWorldBackend : public SimBackend {
 public:
  /// A HeadWorld config for serving a NAO as nao_spec gives it: the top camera's 640x480 and vertical
  /// field of view, the head's range and HeadYaw's top speed.
  static HeadWorldConfig default_config();
  /// Builds the world (loads the MJCF, makes its GL context); `config` validated by HeadWorld.
  explicit HeadWorldBackend(HeadWorldConfig config = default_config());
  /// Releases the world and its GL context.
  ~HeadWorldBackend() override;
  /// HeadWorld::yaw().
  double yaw() override;
  /// HeadWorld::set_yaw_target().
  void set_yaw_target(double target, double fraction_max_speed) override;
  /// HeadWorld::pitch(): the camera follows HeadPitch.
  double pitch() override;
  /// HeadWorld::set_pitch_target().
  void set_pitch_target(double target, double fraction_max_speed) override;
  /// HeadWorld::step(seconds).
  void advance(double seconds) override;
  /// The world's frame, resized to width x height by area averaging (resize_area: a box filter for
  /// the whole-number factors of NAOqi's resolutions).
  Image render(int width, int height) override;
  /// HeadWorld::yaw_limits().
  std::pair<double, double> yaw_limits() override;
  /// The world's max_speed.
  double max_yaw_velocity() override;
  /// HeadWorld::reset(side, seed).
  bool reset_scene(StartSide side, std::uint64_t seed) override;
  /// HeadWorld::ground_truth().
  std::optional<GroundTruth> ground_truth() override;
  /// HeadWorld::object_azimuth().
  std::optional<double> object_azimuth() override;
  /// HeadWorld::set_object_azimuth(rad).
  bool set_object_azimuth(double rad) override;
  /// The world itself.
  HeadWorld& world() { return *world_; }

 private:
  std::unique_ptr<HeadWorld> world_;
};

}  // namespace anv1::nao
