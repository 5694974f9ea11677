// HeadWorld: the simulated head as a HeadRobot. It ties together the loaded model (head_model), the
// servos (head_servos), the object in the scene (object_placement), the renderer (scene_renderer)
// and the camera geometry that labels and places the object (camera_geometry).
#include "anv1/env/head_world.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "anv1/core/rng.hpp"
#include "anv1/core/validate.hpp"
#include "head_model.hpp"
#include "head_servos.hpp"
#include "mujoco_errors.hpp"
#include "object_placement.hpp"
#include "anv1/core/angles.hpp"
#include "scene_renderer.hpp"

namespace anv1 {

namespace {


struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

head_detail::ServoSettings servo_settings(const HeadWorldConfig& c) {
  head_detail::ServoSettings s;
  s.yaw_min = c.yaw_min;
  s.yaw_max = c.yaw_max;
  s.pitch_min = c.pitch_min;
  s.pitch_max = c.pitch_max;
  s.max_speed = c.max_speed;
  s.settle_tolerance = c.settle_tolerance;
  s.settle_velocity = c.settle_velocity;
  return s;
}

head_detail::RenderSettings render_settings(const HeadWorldConfig& c, const CameraLens& lens) {
  head_detail::RenderSettings s;
  s.width = c.width;
  s.height = c.height;
  s.shadows = c.shadows;
  s.antialias = c.antialias;
  s.tan_half_fovy = lens.tan_half_fovy;
  return s;
}

std::unique_ptr<mjData, DataDeleter> make_data(const mjModel* m) {
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m));
  if (!d) throw MujocoError("mj_makeData failed");
  return d;
}

}  // namespace

// Members in construction order: the physics state before the GL context, as the renderer is the
// slow part and the first to be freed.
struct HeadWorld::Impl {
  Impl(HeadWorldConfig config, std::shared_ptr<const HeadModel> shared_model)
      : cfg(std::move(config)),
        model(std::move(shared_model)),
        M(model->impl()),
        lens(CameraLens::from_fovy(cfg.fovy_deg, cfg.width, cfg.height)),
        d(make_data(M.m)),
        object(cfg.object ? *cfg.object : ObjectSpec{}),
        look(cfg.look),
        servos(M, servo_settings(cfg)),
        renderer(M, render_settings(cfg, lens)) {}

  HeadWorldConfig cfg;
  std::shared_ptr<const HeadModel> model;
  const HeadModel::Impl& M;
  CameraLens lens;
  std::unique_ptr<mjData, DataDeleter> d;
  ObjectSpec object;
  SceneLook look;
  head_detail::HeadServos servos;
  head_detail::SceneRenderer renderer;

  const mjModel* m() const { return M.m; }

  // Kinematics only: joint angles -> camera pose, and the mocap object moved.
  void forward() {
    mj_kinematics(m(), d.get());
    mj_camlight(m(), d.get());
    detail::check_mujoco_warnings("HeadWorld kinematics", d.get());
  }

  void set_pose(double yaw, double pitch) {
    servos.set_pose(d.get(), yaw, pitch);
    forward();
  }

  void sync_object() { head_detail::write_object_pose(M, d.get(), object); }

  CameraPose pose() const {
    CameraPose p;
    const mjtNum* pos = d->cam_xpos + 3 * M.camera;
    const mjtNum* R = d->cam_xmat + 9 * M.camera;
    for (std::size_t i = 0; i < 3; ++i) p.position[i] = pos[i];
    for (std::size_t i = 0; i < 9; ++i) p.rotation[i] = R[i];
    return p;
  }
};

HeadWorld::HeadWorld(HeadWorldConfig config)
    : HeadWorld(config, HeadModel::load(config.mjcf_xml, config.mjcf_path)) {}

HeadWorld::HeadWorld(HeadWorldConfig config, std::shared_ptr<const HeadModel> model) {
  config.validate();
  if (!model) throw std::invalid_argument("model must not be null");
  detail::install_mujoco_handlers();
  impl_ = std::make_unique<Impl>(std::move(config), std::move(model));
  Impl& I = *impl_;
  I.set_pose(I.cfg.start_yaw, I.cfg.start_pitch);
  I.sync_object();
  I.forward();
}

HeadWorld::~HeadWorld() = default;

void HeadWorld::reset(StartSide start, std::uint64_t seed) {
  Impl& I = *impl_;
  if (!is_start_side(start)) throw std::invalid_argument("start must be one of the 9 cells' starts");
  const int s = static_cast<int>(start);
  const Cell cell = start_cell(start);
  const int column = *cell_column(cell), row = *cell_row(cell);
  mj_resetData(I.m(), I.d.get());
  I.set_pose(I.cfg.start_yaw, I.cfg.start_pitch);
  Rng rng(derive_seed(seed, {0x5e7, static_cast<std::uint64_t>(s)}));
  ObjectSpec o = I.cfg.object ? *I.cfg.object : random_object(derive_seed(seed, {0x100c}));
  // The start cell's centre plus jitter (the middle row: v = 0.5 exactly, as before the rows). A draw
  // whose object would stick out of the image or touch the scene is re-drawn (same seed, same
  // sequence); when none of kMaxDraws fits, reset fails rather than keep the last bad placement.
  // A top or bottom row leaves an object a sixth of the image to fit in on that axis too (and the
  // bottom row has the table in front): there, a drawn look that fits nowhere is replaced by the next
  // look of the seed, up to kMaxLooks. The middle row keeps its one look (its scenes are unchanged).
  o.visible = true;
  const CameraPose pose = I.pose();
  const ObjectSpec before = I.object;
  constexpr int kMaxDraws = 50;
  const int max_looks = I.cfg.object || row == 1 ? 1 : 10;
  int out_of_view = 0, colliding = 0;
  for (int attempt = 0;; ++attempt) {
    if (attempt == kMaxDraws * max_looks) {
      I.object = before;
      I.sync_object();
      I.forward();
      throw std::runtime_error(
          std::string("HeadWorld::reset: no placement for the ") + start_side_name(start) + " start after " +
          std::to_string(attempt) + " draws (" + std::to_string(out_of_view) + " out of view, " +
          std::to_string(colliding) + " colliding): the object, start_depth_min/max or the scene leave no room");
    }
    if (attempt > 0 && attempt % kMaxDraws == 0) {
      o = random_object(derive_seed(seed, {0x100c, static_cast<std::uint64_t>(attempt / kMaxDraws)}));
      o.visible = true;
    }
    const double u = (static_cast<double>(column) + 0.5) / 3.0 + rng.uniform(-1.0, 1.0) * I.cfg.start_jitter;
    const double v = (static_cast<double>(row) + 0.5) / 3.0 + rng.uniform(-1.0, 1.0) * I.cfg.start_jitter;
    const double depth = rng.uniform(I.cfg.start_depth_min, I.cfg.start_depth_max);
    o.position = unproject_point(pose, I.lens, u, v, depth);
    const double yaw_jitter = rng.uniform(-0.3, 0.3);
    if (o.shape == ObjectShape::Sign) {
      o.yaw = std::atan2(o.position[1] - pose.position[1], o.position[0] - pose.position[0]) + yaw_jitter;
    } else if (!I.cfg.object) {
      o.yaw = rng.uniform(-kPi, kPi);
    }
    I.object = o;
    const bool in_view = project_object().fully_in_view;
    const bool collides = in_view && object_collides();
    if (in_view && !collides) break;
    (in_view ? colliding : out_of_view) += 1;
  }
  I.sync_object();
  I.forward();
}

Image HeadWorld::observe() { return render(); }

double HeadWorld::yaw() { return impl_->d->qpos[impl_->M.yaw_qpos]; }

double HeadWorld::joint_pitch() const { return impl_->d->qpos[impl_->M.pitch_qpos]; }

double HeadWorld::pitch() { return joint_pitch(); }

void HeadWorld::apply(HeadCommand command) {
  Impl& I = *impl_;
  switch (command) {
    case HeadCommand::MoveLeft: set_yaw_target(yaw() + I.cfg.yaw_increment, I.cfg.move_speed_fraction); break;
    case HeadCommand::MoveRight: set_yaw_target(yaw() - I.cfg.yaw_increment, I.cfg.move_speed_fraction); break;
    // Positive pitch looks down: up is the smaller angle.
    case HeadCommand::MoveUp: set_pitch_target(pitch() - I.cfg.pitch_increment, I.cfg.move_speed_fraction); break;
    case HeadCommand::MoveDown: set_pitch_target(pitch() + I.cfg.pitch_increment, I.cfg.move_speed_fraction); break;
    case HeadCommand::NoMovement: set_yaw_target(yaw(), I.cfg.move_speed_fraction); break;
    default: throw std::invalid_argument("command must be move-left, no-movement, move-right, move-up or move-down");
  }
  settle();
}

std::optional<GroundTruth> HeadWorld::ground_truth() {
  if (!impl_->object.visible) return GroundTruth{};
  return project_object().centre;
}

namespace {
void require_speed_fraction(const char* method, double fraction_max_speed) {
  require(fraction_max_speed > 0.0 && fraction_max_speed <= 1.0, std::string(method) + ".fraction_max_speed",
          "in (0, 1]", format_number(fraction_max_speed));
}
}  // namespace

void HeadWorld::set_yaw_target(double rad, double fraction_max_speed) {
  require_finite("HeadWorld::set_yaw_target.rad", rad);
  require_speed_fraction("HeadWorld::set_yaw_target", fraction_max_speed);
  impl_->servos.set_yaw_target(rad, fraction_max_speed);
}

void HeadWorld::set_pitch_target(double rad, double fraction_max_speed) {
  require_finite("HeadWorld::set_pitch_target.rad", rad);
  require_speed_fraction("HeadWorld::set_pitch_target", fraction_max_speed);
  impl_->servos.set_pitch_target(rad, fraction_max_speed);
}

double HeadWorld::yaw_target() const { return impl_->servos.yaw_target(); }

void HeadWorld::step(double seconds) {
  Impl& I = *impl_;
  require_in("HeadWorld::step.seconds", seconds, 0.0, 3600.0);
  const long n = std::lround(seconds / I.m()->opt.timestep);
  for (long i = 0; i < n; ++i) I.servos.step(I.m(), I.d.get());
  I.forward();
}

bool HeadWorld::settle() {
  Impl& I = *impl_;
  const long max_steps = std::lround(I.cfg.settle_timeout / I.m()->opt.timestep);
  bool ok = I.servos.settled(I.d.get());
  for (long i = 0; i < max_steps && !ok; ++i) {
    I.servos.step(I.m(), I.d.get());
    ok = I.servos.settled(I.d.get());
  }
  I.forward();
  return ok;
}

void HeadWorld::set_pose(double yaw, double pitch) {
  require_finite("HeadWorld::set_pose.yaw", yaw);
  require_finite("HeadWorld::set_pose.pitch", pitch);
  impl_->set_pose(yaw, pitch);
}

std::pair<double, double> HeadWorld::yaw_limits() const { return {impl_->cfg.yaw_min, impl_->cfg.yaw_max}; }
std::pair<double, double> HeadWorld::pitch_limits() const { return {impl_->cfg.pitch_min, impl_->cfg.pitch_max}; }
double HeadWorld::sim_time() const { return impl_->d->time; }

void HeadWorld::place_object(const ObjectSpec& object) {
  object.validate();
  impl_->object = object;
  impl_->sync_object();
  impl_->forward();
}

const ObjectSpec& HeadWorld::object() const { return impl_->object; }

double HeadWorld::object_azimuth() const {
  const auto& p = impl_->object.position;
  return std::atan2(p[1], p[0]);
}

void HeadWorld::set_object_azimuth(double rad) {
  if (!std::isfinite(rad)) throw std::invalid_argument("HeadWorld::set_object_azimuth: azimuth must be finite");
  ObjectSpec o = impl_->object;
  const double r = std::hypot(o.position[0], o.position[1]);
  o.yaw += rad - object_azimuth();
  o.position[0] = r * std::cos(rad);
  o.position[1] = r * std::sin(rad);
  place_object(o);
}

void HeadWorld::set_look(const SceneLook& look) {
  look.validate();
  impl_->look = look;
}

const SceneLook& HeadWorld::look() const { return impl_->look; }

Image HeadWorld::render() {
  Image img;
  render_into(img);
  return img;
}

void HeadWorld::render_into(Image& out) {
  Impl& I = *impl_;
  I.renderer.render(I.d.get(), I.object, I.look, out);
}

GroundTruth HeadWorld::project(const std::array<double, 3>& world_point) const {
  return project_point(impl_->pose(), impl_->lens, world_point);
}

ObjectProjection HeadWorld::project_object() const {
  const Impl& I = *impl_;
  const ObjectSpec& o = I.object;
  ObjectProjection p = project_box(I.pose(), I.lens, o.position, object_box_corners(o));
  if (!o.visible) {
    p.fully_out_of_view = true;
    p.centre.cell = Cell::None;
  }
  return p;
}

std::array<double, 3> HeadWorld::unproject(double u, double v, double depth) const {
  return unproject_point(impl_->pose(), impl_->lens, u, v, depth);
}

bool HeadWorld::object_collides() const {
  return head_detail::object_collides(impl_->M, impl_->d.get(), impl_->object);
}

bool HeadWorld::object_occluded() const {
  return head_detail::object_occluded(impl_->M, impl_->d.get(), camera_position(), impl_->object);
}

std::array<double, 3> HeadWorld::camera_position() const { return impl_->pose().position; }

CameraPose HeadWorld::camera_pose() const { return impl_->pose(); }

const CameraLens& HeadWorld::camera_lens() const { return impl_->lens; }

const HeadWorldConfig& HeadWorld::config() const { return impl_->cfg; }

}  // namespace anv1
