#pragma once
/// \file The MuJoCo head-yaw world: a simulated NAO head (HeadYaw + HeadPitch hinges driven by
/// position actuators) with the NAO top camera, a table, a plain backdrop and one object whose
/// shape, size, colour, texture and pose are set per episode. Rendering is headless (OSMesa).
///
/// Threading: a HeadModel (the parsed MJCF) is immutable and may be shared by any number of threads.
/// A HeadWorld owns its own mjData and its own OSMesa GL context: use one HeadWorld per thread at a
/// time (several HeadWorlds may live on one thread; each makes its context current before drawing).
/// Worlds on different threads draw one at a time: every GL call in the process takes one lock, and
/// the first world sets LP_NUM_THREADS=0 (llvmpipe rasterizes in the caller), because Mesa 22.3's
/// llvmpipe reads every context's pending work when one thread maps a buffer (glReadPixels does) and
/// crashes when another thread is changing it. Building the scene and stepping physics stay parallel.
///
/// Costs (bench/render; llvmpipe on this project's shared 2-core machine, one thread):
/// - constructing a HeadWorld: ~70 ms (llvmpipe compiles its shaders per GL context; the first in a
///   process ~150 ms): make one per worker and reuse it. HeadModel::load: ~4 ms.
/// - render()/observe(): ~0.2 ms at 64x64, ~0.3 ms at 128, ~0.65 ms at 224 without shadows;
///   shadows on: ~2.5 / 2.9 / 4.4 ms.
/// - apply(): ~0.15 ms wall (simulates ~0.16 s at 2 ms steps for a 10 deg move at half speed; no
///   rendering). reset(): ~0.1 ms. ground_truth(): ~1 us.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "anv1/core/cell.hpp"
#include "anv1/core/head_robot.hpp"
#include "anv1/core/image.hpp"
#include "anv1/core/nao_spec.hpp"
#include "anv1/env/camera_geometry.hpp"
#include "anv1/env/head_scene.hpp"

namespace anv1 {

/// A MuJoCo error or warning (malformed MJCF, engine warning during a step, GL context failure).
struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Settings of a HeadWorld; every field has a default and is validated by the constructor (the
/// ranges in the comments are what validate() accepts).
struct HeadWorldConfig {
  /// MJCF text to load; when empty, `mjcf_path` is read; when both are empty, the scene built into
  /// the library (models/head_world.xml at build time) is used.
  std::string mjcf_xml;
  std::string mjcf_path;  ///< MJCF file (used when mjcf_xml is empty)

  int width = 64;   ///< image width, pixels, [8, 1024]
  int height = 64;  ///< image height, pixels, [8, 1024]
  /// Vertical field of view, degrees, (1, 170); the NAO top camera's. The horizontal one follows
  /// from the aspect ratio (60.97 deg for a 4:3 image, 47.64 for the default square image).
  double fovy_deg = nao_spec::kTopCameraVerticalFovDeg;
  bool shadows = false;    ///< shadow mapping (about 8x slower on llvmpipe)
  bool antialias = false;  ///< 4x multisampling

  double yaw_increment = 0.17453292519943295;  ///< rad added per Move Left/Right, (0, 1]; default 10 deg
  /// rad per Move Up/Down, (0, 1]; default 10 deg. A row spans the same angle as a column in the
  /// default square image (47.64 deg each way), and a top or bottom start lies 14.5-18.2 deg off the
  /// axis (the row's centre, 16.4 deg, +- start_jitter), so one 10 deg step brings it 4-8 deg off,
  /// inside the centre row's +-8.4 deg; the same reasoning as the yaw's.
  double pitch_increment = 0.17453292519943295;
  double yaw_min = nao_spec::kHeadYawMin;      ///< command clamp, rad, within [-pi, pi], < yaw_max
  double yaw_max = nao_spec::kHeadYawMax;      ///< command clamp, rad
  double pitch_min = nao_spec::kHeadPitchMin;  ///< rad, < pitch_max, within [-pi/2, pi/2]
  double pitch_max = nao_spec::kHeadPitchMax;  ///< rad
  double start_yaw = 0.0;                      ///< reset() yaw, rad, within [yaw_min, yaw_max]
  double start_pitch = 0.0;                    ///< reset() pitch, rad, within [pitch_min, pitch_max]
  double max_speed = nao_spec::kHeadYawMaxVelocity;  ///< joint speed at fraction 1, rad/s (NAO HeadYaw), (0, 50]
  double move_speed_fraction = 0.5;            ///< fraction of max_speed apply() moves at, (0, 1]
  double settle_tolerance = 0.002;             ///< |target - yaw| to count as settled, rad, [1e-6, 0.1]
  double settle_velocity = 0.02;               ///< |yaw rate| to count as settled, rad/s, [1e-6, 1]
  double settle_timeout = 3.0;                 ///< simulated seconds settle() may take, (0, 60]

  /// reset(): when set, this object (its position is replaced by the start placement); when empty,
  /// shape, size and colour are drawn from the reset seed.
  std::optional<ObjectSpec> object;
  double start_depth_min = 0.55;      ///< reset(): object distance along the camera axis, m, > 0.1
  double start_depth_max = 0.85;      ///< m, >= start_depth_min
  /// reset(): +- variation of the image position, fraction of the image, [0, 0.1]. At 0.04 a left
  /// or right start lies 12-20 deg off the axis, so one 10 deg move always centres the object.
  double start_jitter = 0.04;
  SceneLook look;                     ///< appearance (reset() does not change it)

  /// Throws ConfigError ("HeadWorldConfig.<field> must be <requirement>, got <value>", e.g.
  /// "HeadWorldConfig.look.ambient ...") for the first field outside its range.
  void validate() const;
};

/// The MJCF scene compiled into the library (the text of models/head_world.xml at build time).
const std::string& head_world_builtin_mjcf();

/// A parsed, compiled MJCF scene (an immutable mjModel); share it between HeadWorlds and threads.
class HeadModel {
 public:
  /// Loads `mjcf_xml`, or the file `mjcf_path`, or the built-in scene (both empty). Throws
  /// MujocoError with MuJoCo's message for malformed MJCF, and when a required name (joints
  /// "HeadYaw"/"HeadPitch", actuators, camera "CameraTop", geoms "object", "backdrop*",
  /// "table_top", light "key") is missing.
  static std::shared_ptr<const HeadModel> load(const std::string& mjcf_xml, const std::string& mjcf_path = "");
  ~HeadModel();
  HeadModel(const HeadModel&) = delete;
  HeadModel& operator=(const HeadModel&) = delete;
  /// Model timestep, seconds.
  double timestep() const;
  /// HeadYaw range from the MJCF, rad.
  std::pair<double, double> joint_yaw_range() const;

  /// The binding to MuJoCo: the mjModel and the ids of the bound names (src/env/head/head_model.hpp).
  struct Impl;
  /// Internal (used by HeadWorld).
  const Impl& impl() const { return *impl_; }

 private:
  HeadModel();
  std::unique_ptr<Impl> impl_;
};

/// The projection of the object's bounding box into the image (HeadWorld::project_object). A hidden
/// object (ObjectSpec::visible false) is fully out of view and its centre's cell is None.
using ObjectProjection = BoxProjection;

/// The simulated head: implements HeadRobot, plus what a NAO simulator server needs.
class HeadWorld final : public HeadRobot {
 public:
  /// Loads the MJCF named by `config` (see HeadWorldConfig::mjcf_xml) and makes a GL context.
  explicit HeadWorld(HeadWorldConfig config = {});
  /// Uses an already loaded model (the cheap way to make one HeadWorld per worker thread).
  HeadWorld(HeadWorldConfig config, std::shared_ptr<const HeadModel> model);
  ~HeadWorld() override;
  HeadWorld(const HeadWorld&) = delete;
  HeadWorld& operator=(const HeadWorld&) = delete;

  // --- HeadRobot ---
  /// Head to (start_yaw, start_pitch) at rest; the object to the start's cell (start_cell: its
  /// column and row), at a depth in [start_depth_min, start_depth_max], jittered by the seed; its
  /// look from config.object or drawn from the seed. The same seed gives the same scene (the middle
  /// row's three starts: the same scenes as before the other six existed).
  void reset(StartSide start, std::uint64_t seed) override;
  /// render().
  Image observe() override;
  /// HeadYaw joint angle, rad.
  double yaw() override;
  /// HeadPitch joint angle, rad (positive looks down).
  double pitch() override;
  /// Move Left/Right: target = yaw() +- yaw_increment (MoveLeft adds), clamped to [yaw_min, yaw_max];
  /// Move Up/Down: target = pitch() -+ pitch_increment (MoveUp subtracts: the camera tilts up),
  /// clamped to [pitch_min, pitch_max]. Moves at move_speed_fraction and simulates (no rendering)
  /// until settled or settle_timeout.
  void apply(HeadCommand command) override;
  /// The object's projected centre, its cell (None out of view) and bearing.
  std::optional<GroundTruth> ground_truth() override;

  // --- simulator control ---
  /// Non-blocking: the yaw set point moves toward `rad` (clamped to the limits) at
  /// fraction_max_speed * max_speed (fraction in (0, 1], else std::invalid_argument); step() or
  /// settle() make it happen.
  void set_yaw_target(double rad, double fraction_max_speed = 1.0);
  /// As set_yaw_target, for HeadPitch.
  void set_pitch_target(double rad, double fraction_max_speed = 1.0);
  /// Current yaw target, rad (after clamping).
  double yaw_target() const;
  /// HeadPitch joint angle, rad (pitch(), for a const world).
  double joint_pitch() const;
  /// Advances the physics by `seconds` (>= 0, rounded to whole timesteps).
  void step(double seconds);
  /// Steps until both joints are within settle_tolerance of their targets and slower than
  /// settle_velocity, at most settle_timeout of simulated time. Returns true when settled.
  bool settle();
  /// Puts the joints at (yaw, pitch) at rest instantly, targets included (clamped). For datasets.
  void set_pose(double yaw, double pitch);
  /// [yaw_min, yaw_max] of the config.
  std::pair<double, double> yaw_limits() const;
  /// [pitch_min, pitch_max] of the config.
  std::pair<double, double> pitch_limits() const;
  /// Simulated time since construction, s.
  double sim_time() const;

  // --- scene ---
  /// Places the object explicitly (validated).
  void place_object(const ObjectSpec& object);
  /// The object as placed now.
  const ObjectSpec& object() const;
  /// The object's azimuth about the head's yaw axis (the world z axis through the origin), rad,
  /// positive to the robot's left: where a moving object is on its arc (the tracking task).
  double object_azimuth() const;
  /// Moves the object on its arc about the yaw axis to azimuth `rad` (finite, else
  /// std::invalid_argument): its distance from the axis and its height are kept, and it turns with
  /// the arc, so the head sees the same face of it from every bearing.
  void set_object_azimuth(double rad);
  /// Sets backdrop, table and light (validated).
  void set_look(const SceneLook& look);
  /// The current appearance.
  const SceneLook& look() const;

  // --- camera ---
  /// An RGB frame of config width x height, rows top-down.
  Image render();
  /// Renders into `out` (resized when needed), avoiding an allocation per frame.
  void render_into(Image& out);
  /// Projects a world point with the current camera pose.
  GroundTruth project(const std::array<double, 3>& world_point) const;
  /// Projects the object's centre and bounding box.
  ObjectProjection project_object() const;
  /// The world point at normalised image position (u, v) and distance `depth` along the camera axis.
  std::array<double, 3> unproject(double u, double v, double depth) const;
  /// True when the object's bounding box overlaps a backdrop wall, the table (treated as a solid
  /// block from the floor to its top, so an object under it counts), or the floor.
  bool object_collides() const;
  /// True when the line of sight from the camera to the object's centre meets the scene (table,
  /// walls, floor) first, e.g. an object behind a wall or under the table top.
  bool object_occluded() const;
  /// Camera position in the world, m.
  std::array<double, 3> camera_position() const;
  /// The camera's current pose, for the functions of camera_geometry.hpp.
  CameraPose camera_pose() const;
  /// The lens of the configured field of view and image size.
  const CameraLens& camera_lens() const;

  /// The validated config.
  const HeadWorldConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace anv1
