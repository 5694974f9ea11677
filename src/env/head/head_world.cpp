#include "anv1/env/head_world.hpp"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <sstream>
#include <vector>

#include "anv1/core/rng.hpp"
#include "mujoco_errors.hpp"
#include "validation.hpp"

namespace anv1 {

namespace {

using head_detail::bad;
using head_detail::fmt;
using head_detail::kPi;

void check_range(const char* field, double x, double lo, double hi, const char* range) {
  if (!(x >= lo && x <= hi)) bad(field, range, x);
}

void check_rgb(const std::string& field, const std::array<double, 3>& c) {
  for (int i = 0; i < 3; ++i)
    if (!(c[static_cast<std::size_t>(i)] >= 0.0 && c[static_cast<std::size_t>(i)] <= 1.0))
      bad(field + "[" + std::to_string(i) + "]", "in [0, 1]", c[static_cast<std::size_t>(i)]);
}

}  // namespace

// --------------------------------------------------------------------------- names, validation

const char* object_shape_name(ObjectShape s) {
  switch (s) {
    case ObjectShape::Box: return "box";
    case ObjectShape::Cylinder: return "cylinder";
    case ObjectShape::Sphere: return "sphere";
    case ObjectShape::Sign: return "sign";
  }
  return "?";
}

ObjectShape parse_object_shape(const std::string& name) {
  for (int i = 0; i < kNumObjectShapes; ++i)
    if (name == object_shape_name(static_cast<ObjectShape>(i))) return static_cast<ObjectShape>(i);
  throw std::invalid_argument("unknown object type '" + name + "' (known: box, cylinder, sphere, sign)");
}

const char* object_texture_name(ObjectTexture t) {
  switch (t) {
    case ObjectTexture::None: return "none";
    case ObjectTexture::Checker: return "checker";
    case ObjectTexture::Gradient: return "gradient";
    case ObjectTexture::Noise: return "noise";
  }
  return "?";
}

ObjectTexture parse_object_texture(const std::string& name) {
  for (int i = 0; i < kNumObjectTextures; ++i)
    if (name == object_texture_name(static_cast<ObjectTexture>(i))) return static_cast<ObjectTexture>(i);
  throw std::invalid_argument("unknown object texture '" + name + "' (known: none, checker, gradient, noise)");
}

void validate(const ObjectSpec& o) {
  const int shape = static_cast<int>(o.shape);
  if (shape < 0 || shape >= kNumObjectShapes)
    throw std::invalid_argument("object.shape: unknown object type " + std::to_string(shape) +
                                " (known: 0 box, 1 cylinder, 2 sphere, 3 sign)");
  const int tex = static_cast<int>(o.texture);
  if (tex < 0 || tex >= kNumObjectTextures)
    throw std::invalid_argument("object.texture: unknown texture " + std::to_string(tex) + " (known: 0..3)");
  for (int i = 0; i < 3; ++i) {
    const double h = o.half_size[static_cast<std::size_t>(i)];
    if (!(h >= 0.001 && h <= 1.0)) bad("object.half_size[" + std::to_string(i) + "]", "in [0.001, 1] m", h);
  }
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(o.position[static_cast<std::size_t>(i)]))
      bad("object.position[" + std::to_string(i) + "]", "finite", o.position[static_cast<std::size_t>(i)]);
  if (!std::isfinite(o.yaw)) bad("object.yaw", "finite", o.yaw);
  check_rgb("object.rgb", o.rgb);
}

void validate(const SceneLook& s) {
  check_rgb("look.backdrop_rgb", s.backdrop_rgb);
  check_rgb("look.table_rgb", s.table_rgb);
  check_range("look.light_intensity", s.light_intensity, 0.0, 1.5, "in [0, 1.5]");
  check_range("look.ambient", s.ambient, 0.0, 1.0, "in [0, 1]");
  if (!std::isfinite(s.light_azimuth)) bad("look.light_azimuth", "finite", s.light_azimuth);
  if (!(s.light_elevation > 0.0 && s.light_elevation <= kPi / 2))
    bad("look.light_elevation", "in (0, pi/2] rad", s.light_elevation);
}

void validate(const HeadWorldConfig& c) {
  if (c.width < 8 || c.width > 1024) bad("width", "in [8, 1024]", c.width);
  if (c.height < 8 || c.height > 1024) bad("height", "in [8, 1024]", c.height);
  if (!(c.fovy_deg > 1.0 && c.fovy_deg < 170.0)) bad("fovy_deg", "in (1, 170) degrees", c.fovy_deg);
  if (!(c.yaw_increment > 0.0 && c.yaw_increment <= 1.0)) bad("yaw_increment", "in (0, 1] rad", c.yaw_increment);
  check_range("yaw_min", c.yaw_min, -kPi, kPi, "in [-pi, pi] rad");
  check_range("yaw_max", c.yaw_max, -kPi, kPi, "in [-pi, pi] rad");
  if (!(c.yaw_min < c.yaw_max)) bad("yaw_min", "< yaw_max (" + fmt(c.yaw_max) + ")", c.yaw_min);
  check_range("pitch_min", c.pitch_min, -kPi / 2, kPi / 2, "in [-pi/2, pi/2] rad");
  check_range("pitch_max", c.pitch_max, -kPi / 2, kPi / 2, "in [-pi/2, pi/2] rad");
  if (!(c.pitch_min < c.pitch_max)) bad("pitch_min", "< pitch_max (" + fmt(c.pitch_max) + ")", c.pitch_min);
  if (!(c.start_yaw >= c.yaw_min && c.start_yaw <= c.yaw_max))
    bad("start_yaw", "in [yaw_min, yaw_max] = [" + fmt(c.yaw_min) + ", " + fmt(c.yaw_max) + "]", c.start_yaw);
  if (!(c.start_pitch >= c.pitch_min && c.start_pitch <= c.pitch_max))
    bad("start_pitch", "in [pitch_min, pitch_max] = [" + fmt(c.pitch_min) + ", " + fmt(c.pitch_max) + "]",
        c.start_pitch);
  if (!(c.max_speed > 0.0 && c.max_speed <= 50.0)) bad("max_speed", "in (0, 50] rad/s", c.max_speed);
  if (!(c.move_speed_fraction > 0.0 && c.move_speed_fraction <= 1.0))
    bad("move_speed_fraction", "in (0, 1]", c.move_speed_fraction);
  check_range("settle_tolerance", c.settle_tolerance, 1e-6, 0.1, "in [1e-6, 0.1] rad");
  check_range("settle_velocity", c.settle_velocity, 1e-6, 1.0, "in [1e-6, 1] rad/s");
  if (!(c.settle_timeout > 0.0 && c.settle_timeout <= 60.0)) bad("settle_timeout", "in (0, 60] s", c.settle_timeout);
  if (!(c.start_depth_min > 0.1 && c.start_depth_min <= 1.5))
    bad("start_depth_min", "in (0.1, 1.5] m", c.start_depth_min);
  if (!(c.start_depth_max >= c.start_depth_min && c.start_depth_max <= 1.5))
    bad("start_depth_max", "in [start_depth_min, 1.5] m", c.start_depth_max);
  check_range("start_jitter", c.start_jitter, 0.0, 0.1, "in [0, 0.1]");
  if (c.object) validate(*c.object);
  validate(c.look);
}

ObjectSpec random_object(std::uint64_t seed) {
  Rng rng(derive_seed(seed, {0x0b1ec7}));
  ObjectSpec o;
  o.shape = static_cast<ObjectShape>(rng.below(kNumObjectShapes));
  const double a = rng.uniform(0.025, 0.065);
  switch (o.shape) {
    case ObjectShape::Box: o.half_size = {a, rng.uniform(0.6, 1.4) * a, rng.uniform(0.6, 1.4) * a}; break;
    case ObjectShape::Cylinder: o.half_size = {a, a, rng.uniform(0.8, 1.6) * a}; break;
    case ObjectShape::Sphere: o.half_size = {a, a, a}; break;
    case ObjectShape::Sign: o.half_size = {0.004, rng.uniform(1.0, 1.6) * a, rng.uniform(0.8, 1.4) * a}; break;
  }
  // Saturated colours in a random hue (HSV), so the object stands out of a plain backdrop.
  const double h = rng.uniform(0.0, 6.0), s = rng.uniform(0.55, 1.0), v = rng.uniform(0.45, 1.0);
  const double c = v * s, x = c * (1.0 - std::fabs(std::fmod(h, 2.0) - 1.0)), m = v - c;
  std::array<double, 3> rgb{};
  switch (static_cast<int>(h)) {
    case 0: rgb = {c, x, 0}; break;
    case 1: rgb = {x, c, 0}; break;
    case 2: rgb = {0, c, x}; break;
    case 3: rgb = {0, x, c}; break;
    case 4: rgb = {x, 0, c}; break;
    default: rgb = {c, 0, x}; break;
  }
  for (auto& ch : rgb) ch = std::clamp(ch + m, 0.0, 1.0);
  o.rgb = rgb;
  o.texture = rng.bernoulli(0.5) ? ObjectTexture::None
                                 : static_cast<ObjectTexture>(1 + rng.below(kNumObjectTextures - 1));
  o.yaw = rng.uniform(-kPi, kPi);
  return o;
}

// --------------------------------------------------------------------------- HeadModel

struct HeadModel::Impl {
  mjModel* m = nullptr;
  int yaw_joint = -1, pitch_joint = -1;
  int yaw_qpos = -1, pitch_qpos = -1, yaw_dof = -1, pitch_dof = -1;
  int yaw_act = -1, pitch_act = -1;
  int camera = -1;
  int object_geom = -1, object_mocap = -1, object_body = -1;
  int table_geom = -1;
  std::vector<int> backdrop_geoms;
  int key_light = -1;
  std::array<int, kNumObjectTextures> texture_material{-1, -1, -1, -1};
  ~Impl() {
    if (m) mj_deleteModel(m);
  }
};

HeadModel::HeadModel() : impl_(std::make_unique<Impl>()) {}
HeadModel::~HeadModel() = default;

double HeadModel::timestep() const { return impl_->m->opt.timestep; }

std::pair<double, double> HeadModel::joint_yaw_range() const {
  const mjModel* m = impl_->m;
  return {m->jnt_range[2 * impl_->yaw_joint], m->jnt_range[2 * impl_->yaw_joint + 1]};
}

std::shared_ptr<const HeadModel> HeadModel::load(const std::string& mjcf_xml, const std::string& mjcf_path) {
  detail::install_mujoco_handlers();
  std::shared_ptr<HeadModel> hm(new HeadModel());
  Impl& I = *hm->impl_;
  char err[1024] = {0};
  const std::string& xml = mjcf_xml.empty() && mjcf_path.empty() ? head_world_builtin_mjcf() : mjcf_xml;
  const std::string what = xml.empty() ? "'" + mjcf_path + "'" : std::string("the MJCF text");
  if (!xml.empty()) {
    // mjVFS is about 2 MB: on the heap, never the stack.
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "anv1_head_world.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
      throw MujocoError("cannot stage the MJCF text in a MuJoCo VFS");
    const int idx = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
    I.m = mj_loadXML(name, vfs.get(), err, sizeof(err));
    mj_deleteVFS(vfs.get());
  } else {
    I.m = mj_loadXML(mjcf_path.c_str(), nullptr, err, sizeof(err));
  }
  if (!I.m) throw MujocoError("cannot load " + what + ": " + (err[0] ? err : "unknown MuJoCo error"));
  detail::check_mujoco_warnings("loading the MJCF");
  const mjModel* m = I.m;
  auto need = [&](int type, const char* name) {
    const int id = mj_name2id(m, type, name);
    if (id < 0) throw MujocoError("the MJCF (" + what + ") lacks the required element '" + std::string(name) + "'");
    return id;
  };
  I.yaw_joint = need(mjOBJ_JOINT, "HeadYaw");
  I.pitch_joint = need(mjOBJ_JOINT, "HeadPitch");
  if (m->jnt_type[I.yaw_joint] != mjJNT_HINGE || m->jnt_type[I.pitch_joint] != mjJNT_HINGE)
    throw MujocoError("the MJCF joints HeadYaw and HeadPitch must be hinges");
  I.yaw_qpos = m->jnt_qposadr[I.yaw_joint];
  I.pitch_qpos = m->jnt_qposadr[I.pitch_joint];
  I.yaw_dof = m->jnt_dofadr[I.yaw_joint];
  I.pitch_dof = m->jnt_dofadr[I.pitch_joint];
  I.yaw_act = need(mjOBJ_ACTUATOR, "HeadYaw_pos");
  I.pitch_act = need(mjOBJ_ACTUATOR, "HeadPitch_pos");
  I.camera = need(mjOBJ_CAMERA, "CameraTop");
  I.object_geom = need(mjOBJ_GEOM, "object");
  I.object_body = m->geom_bodyid[I.object_geom];
  I.object_mocap = m->body_mocapid[I.object_body];
  if (I.object_mocap < 0) throw MujocoError("the MJCF geom 'object' must belong to a mocap body");
  I.table_geom = need(mjOBJ_GEOM, "table_top");
  for (int g = 0; g < m->ngeom; ++g) {
    const char* n = mj_id2name(m, mjOBJ_GEOM, g);
    if (n && std::strncmp(n, "backdrop", 8) == 0) I.backdrop_geoms.push_back(g);
  }
  if (I.backdrop_geoms.empty()) throw MujocoError("the MJCF (" + what + ") has no 'backdrop*' geom");
  I.key_light = need(mjOBJ_LIGHT, "key");
  I.texture_material[1] = need(mjOBJ_MATERIAL, "mat_checker");
  I.texture_material[2] = need(mjOBJ_MATERIAL, "mat_gradient");
  I.texture_material[3] = need(mjOBJ_MATERIAL, "mat_noise");
  return hm;
}

// --------------------------------------------------------------------------- HeadWorld

namespace {

// OSMesa context creation is not documented as thread-safe; it is rare, so serialise it.
std::mutex g_gl_create_mutex;

struct JointDrive {
  double target = 0.0;    // where the caller wants the joint
  double setpoint = 0.0;  // the actuator's current set point, moving toward target
  double speed = 1.0;     // rad/s
};

}  // namespace

struct HeadWorld::Impl {
  HeadWorldConfig cfg;
  std::shared_ptr<const HeadModel> model;
  const HeadModel::Impl* M = nullptr;
  mjData* d = nullptr;
  ObjectSpec object;
  SceneLook look;
  JointDrive yaw, pitch;
  double tan_half_fovy = 0.0, tan_half_fovx = 0.0;

  // Rendering.
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's default framebuffer (MuJoCo draws offscreen)
  mjvScene scn;
  mjvCamera cam;
  mjvOption vopt;
  mjrContext con;
  bool con_made = false, scn_made = false;
  std::vector<unsigned char> rgb;  // bottom-up, as read back

  ~Impl() {
    if (gl) {
      OSMesaMakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, cfg.width, cfg.height);
      if (con_made) mjr_freeContext(&con);
      // Unbind first, so that no thread keeps a dangling current context (a later context could
      // reuse its address and be taken for current).
      OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
      OSMesaDestroyContext(gl);
    }
    if (scn_made) mjv_freeScene(&scn);
    if (d) mj_deleteData(d);
  }

  void make_current() {
    if (!OSMesaMakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, cfg.width, cfg.height))
      throw MujocoError("OSMesaMakeCurrent failed");
  }

  // The context is current only while this world draws, and released afterwards, so that a world
  // may be built on one thread and used on another (never two at once), and several worlds may
  // share a thread.
  struct Current {
    explicit Current(Impl& i) { i.make_current(); }
    ~Current() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
    Current(const Current&) = delete;
    Current& operator=(const Current&) = delete;
  };

  const mjModel* m() const { return M->m; }
  double clamp_yaw(double y) const { return std::clamp(y, cfg.yaw_min, cfg.yaw_max); }
  double clamp_pitch(double p) const { return std::clamp(p, cfg.pitch_min, cfg.pitch_max); }

  void sync_object() {
    mjtNum* p = d->mocap_pos + 3 * M->object_mocap;
    mjtNum* q = d->mocap_quat + 4 * M->object_mocap;
    for (int i = 0; i < 3; ++i) p[i] = object.position[static_cast<std::size_t>(i)];
    q[0] = std::cos(object.yaw / 2);
    q[1] = 0;
    q[2] = 0;
    q[3] = std::sin(object.yaw / 2);
  }

  // Kinematics only: joint angles -> camera pose (and the mocap object).
  void forward() {
    mj_kinematics(m(), d);
    mj_camlight(m(), d);
    detail::check_mujoco_warnings("HeadWorld kinematics", d);
  }

  void step_once() {
    const double dt = m()->opt.timestep;
    for (JointDrive* j : {&yaw, &pitch}) {
      const double delta = j->target - j->setpoint, max = j->speed * dt;
      j->setpoint += std::clamp(delta, -max, max);
    }
    d->ctrl[M->yaw_act] = yaw.setpoint;
    d->ctrl[M->pitch_act] = pitch.setpoint;
    mj_step(m(), d);
  }

  bool settled() const {
    return std::fabs(yaw.target - d->qpos[M->yaw_qpos]) <= cfg.settle_tolerance &&
           std::fabs(pitch.target - d->qpos[M->pitch_qpos]) <= cfg.settle_tolerance &&
           std::fabs(d->qvel[M->yaw_dof]) <= cfg.settle_velocity &&
           std::fabs(d->qvel[M->pitch_dof]) <= cfg.settle_velocity && yaw.setpoint == yaw.target &&
           pitch.setpoint == pitch.target;
  }

  void set_pose(double y, double p) {
    y = clamp_yaw(y);
    p = clamp_pitch(p);
    d->qpos[M->yaw_qpos] = y;
    d->qpos[M->pitch_qpos] = p;
    d->qvel[M->yaw_dof] = 0;
    d->qvel[M->pitch_dof] = 0;
    yaw = {y, y, yaw.speed};
    pitch = {p, p, pitch.speed};
    d->ctrl[M->yaw_act] = y;
    d->ctrl[M->pitch_act] = p;
    forward();
  }

  // Camera frame: x right, y up, looking along -z (MuJoCo's convention).
  std::array<double, 3> to_camera(const std::array<double, 3>& w) const {
    const mjtNum* pos = d->cam_xpos + 3 * M->camera;
    const mjtNum* R = d->cam_xmat + 9 * M->camera;  // columns: camera axes in world
    const double r[3] = {w[0] - pos[0], w[1] - pos[1], w[2] - pos[2]};
    std::array<double, 3> c{};
    for (int i = 0; i < 3; ++i) c[static_cast<std::size_t>(i)] = R[i] * r[0] + R[3 + i] * r[1] + R[6 + i] * r[2];
    return c;
  }

  GroundTruth project(const std::array<double, 3>& w) const {
    const auto c = to_camera(w);
    const double depth = -c[2];
    GroundTruth g;
    g.bearing = std::atan2(-c[0], depth);
    if (depth <= 1e-9) {
      g.cell = Cell::None;
      g.u = c[0] < 0 ? -1.0 : 2.0;
      g.v = 0.5;
      return g;
    }
    g.u = 0.5 + c[0] / depth / (2.0 * tan_half_fovx);
    g.v = 0.5 - c[1] / depth / (2.0 * tan_half_fovy);
    if (g.u >= 0.0 && g.u < 1.0 && g.v >= 0.0 && g.v < 1.0) {
      const int col = std::min(2, static_cast<int>(g.u * 3.0));
      const int row = std::min(2, static_cast<int>(g.v * 3.0));
      g.cell = cell_at(col, row);
    } else {
      g.cell = Cell::None;
    }
    return g;
  }

  // Applies the per-episode look to the abstract scene that mjv_updateScene built from the model.
  void style_scene() {
    const mjModel* mm = m();
    for (int i = 0; i < scn.ngeom;) {
      mjvGeom& g = scn.geoms[i];
      if (g.objtype == mjOBJ_GEOM && g.objid == M->object_geom) {
        if (!object.visible) {
          g = scn.geoms[scn.ngeom - 1];
          --scn.ngeom;
          continue;
        }
        const auto& h = object.half_size;
        switch (object.shape) {
          case ObjectShape::Box:
          case ObjectShape::Sign:
            g.type = mjGEOM_BOX;
            g.size[0] = static_cast<float>(h[0]);
            g.size[1] = static_cast<float>(h[1]);
            g.size[2] = static_cast<float>(h[2]);
            break;
          case ObjectShape::Cylinder:
            g.type = mjGEOM_CYLINDER;
            g.size[0] = g.size[1] = static_cast<float>(h[0]);
            g.size[2] = static_cast<float>(h[2]);
            break;
          case ObjectShape::Sphere:
            g.type = mjGEOM_SPHERE;
            g.size[0] = g.size[1] = g.size[2] = static_cast<float>(h[0]);
            break;
        }
        g.dataid = -1;
        for (int k = 0; k < 3; ++k) g.pos[k] = static_cast<float>(object.position[static_cast<std::size_t>(k)]);
        const float cs = static_cast<float>(std::cos(object.yaw)), sn = static_cast<float>(std::sin(object.yaw));
        const float mat[9] = {cs, -sn, 0, sn, cs, 0, 0, 0, 1};
        std::memcpy(g.mat, mat, sizeof(mat));
        for (int k = 0; k < 3; ++k) g.rgba[k] = static_cast<float>(object.rgb[static_cast<std::size_t>(k)]);
        g.rgba[3] = 1.0f;
        const int mat_id = M->texture_material[static_cast<std::size_t>(object.texture)];
        if (mat_id >= 0) {
          g.texid = mm->mat_texid[mat_id];
          g.texuniform = mm->mat_texuniform[mat_id];
          g.texrepeat[0] = mm->mat_texrepeat[2 * mat_id];
          g.texrepeat[1] = mm->mat_texrepeat[2 * mat_id + 1];
        } else {
          g.texid = -1;
        }
      } else if (g.objtype == mjOBJ_GEOM && g.objid == M->table_geom) {
        for (int k = 0; k < 3; ++k) g.rgba[k] = static_cast<float>(look.table_rgb[static_cast<std::size_t>(k)]);
      } else if (g.objtype == mjOBJ_GEOM &&
                 std::find(M->backdrop_geoms.begin(), M->backdrop_geoms.end(), g.objid) != M->backdrop_geoms.end()) {
        for (int k = 0; k < 3; ++k) g.rgba[k] = static_cast<float>(look.backdrop_rgb[static_cast<std::size_t>(k)]);
      }
      ++i;
    }
    // The key light: the last model light in the scene (the headlight, when on, comes first).
    for (int i = 0; i < scn.nlight; ++i) {
      mjvLight& L = scn.lights[i];
      if (L.headlight) continue;
      const double ce = std::cos(look.light_elevation), se = std::sin(look.light_elevation);
      L.dir[0] = static_cast<float>(ce * std::cos(look.light_azimuth));
      L.dir[1] = static_cast<float>(ce * std::sin(look.light_azimuth));
      L.dir[2] = static_cast<float>(-se);
      for (int k = 0; k < 3; ++k) {
        L.diffuse[k] = static_cast<float>(look.light_intensity);
        L.ambient[k] = static_cast<float>(look.ambient);
      }
      L.castshadow = cfg.shadows ? 1 : 0;
    }
    // The configured field of view (the model's camera fovy is overridden).
    for (int k = 0; k < 2; ++k) {
      mjvGLCamera& c = scn.camera[k];
      c.frustum_top = static_cast<float>(c.frustum_near * tan_half_fovy);
      c.frustum_bottom = -c.frustum_top;
      c.frustum_center = 0.0f;
    }
  }
};

HeadWorld::HeadWorld(HeadWorldConfig config)
    : HeadWorld(config, HeadModel::load(config.mjcf_xml, config.mjcf_path)) {}

HeadWorld::HeadWorld(HeadWorldConfig config, std::shared_ptr<const HeadModel> model)
    : impl_(std::make_unique<Impl>()) {
  validate(config);
  if (!model) throw std::invalid_argument("model must not be null");
  detail::install_mujoco_handlers();
  Impl& I = *impl_;
  I.cfg = std::move(config);
  I.model = std::move(model);
  I.M = &I.model->impl();
  I.tan_half_fovy = std::tan(I.cfg.fovy_deg * kPi / 360.0);
  I.tan_half_fovx = I.tan_half_fovy * I.cfg.width / I.cfg.height;
  I.look = I.cfg.look;
  I.object = I.cfg.object ? *I.cfg.object : ObjectSpec{};
  I.yaw.speed = I.pitch.speed = I.cfg.max_speed;

  I.d = mj_makeData(I.m());
  if (!I.d) throw MujocoError("mj_makeData failed");

  // GL: an OSMesa context, current before mjr_makeContext (MuJoCo loads the GL functions there).
  {
    std::lock_guard<std::mutex> lock(g_gl_create_mutex);
    I.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!I.gl) throw MujocoError("OSMesaCreateContextExt failed");
  }
  I.gl_buffer.assign(static_cast<std::size_t>(I.cfg.width) * I.cfg.height * 4, 0);
  Impl::Current current(I);
  mjv_defaultScene(&I.scn);
  mjv_makeScene(I.m(), &I.scn, 200);
  I.scn_made = true;
  mjv_defaultOption(&I.vopt);
  for (int g = 3; g < mjNGROUP; ++g) I.vopt.geomgroup[g] = 0;  // the robot's own body
  mjv_defaultCamera(&I.cam);
  I.cam.type = mjCAMERA_FIXED;
  I.cam.fixedcamid = I.M->camera;
  I.scn.flags[mjRND_SHADOW] = I.cfg.shadows ? 1 : 0;
  I.scn.flags[mjRND_SKYBOX] = 0;
  I.scn.flags[mjRND_REFLECTION] = 0;
  // mjr_makeContext sizes the offscreen buffer and its multisampling from the model; a shallow
  // copy with those two settings changed leaves the shared model untouched (it is only read).
  mjModel sized = *I.m();
  sized.vis.global.offwidth = std::max(I.cfg.width, 8);
  sized.vis.global.offheight = std::max(I.cfg.height, 8);
  sized.vis.quality.offsamples = I.cfg.antialias ? 4 : 0;
  // No shadow map unless shadows are on: allocating it is most of a context's creation time.
  if (!I.cfg.shadows) sized.vis.quality.shadowsize = 0;
  mjr_defaultContext(&I.con);
  mjr_makeContext(&sized, &I.con, mjFONTSCALE_50);
  I.con_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &I.con);
  if (I.con.currentBuffer != mjFB_OFFSCREEN) throw MujocoError("no offscreen framebuffer in the GL context");
  if (I.con.offWidth < I.cfg.width || I.con.offHeight < I.cfg.height)
    throw MujocoError("offscreen framebuffer smaller than the image");
  I.rgb.assign(static_cast<std::size_t>(I.cfg.width) * I.cfg.height * 3, 0);

  I.set_pose(I.cfg.start_yaw, I.cfg.start_pitch);
  I.sync_object();
  I.forward();
}

HeadWorld::~HeadWorld() = default;

void HeadWorld::reset(StartSide start, std::uint64_t seed) {
  Impl& I = *impl_;
  const int s = static_cast<int>(start);
  if (s < 0 || s > 2) throw std::invalid_argument("start must be left, center or right");
  mj_resetData(I.m(), I.d);
  I.set_pose(I.cfg.start_yaw, I.cfg.start_pitch);
  Rng rng(derive_seed(seed, {0x5e7, static_cast<std::uint64_t>(s)}));
  ObjectSpec o = I.cfg.object ? *I.cfg.object : random_object(derive_seed(seed, {0x100c}));
  // Middle row; the column of the start side, at a cell's centre plus jitter. A draw whose object
  // would stick out of the image or touch the scene is re-drawn (same seed, same sequence).
  o.visible = true;
  for (int attempt = 0; attempt < 50; ++attempt) {
    const double u = (static_cast<double>(s) + 0.5) / 3.0 + rng.uniform(-1.0, 1.0) * I.cfg.start_jitter;
    const double v = 0.5 + rng.uniform(-1.0, 1.0) * I.cfg.start_jitter;
    const double depth = rng.uniform(I.cfg.start_depth_min, I.cfg.start_depth_max);
    o.position = unproject(u, v, depth);
    const double yaw_jitter = rng.uniform(-0.3, 0.3);
    if (o.shape == ObjectShape::Sign) {
      const auto cp = camera_position();
      o.yaw = std::atan2(o.position[1] - cp[1], o.position[0] - cp[0]) + yaw_jitter;
    } else if (!I.cfg.object) {
      o.yaw = rng.uniform(-kPi, kPi);
    }
    I.object = o;
    if (project_object().fully_in_view && !object_collides()) break;
  }
  I.sync_object();
  I.forward();
}

Image HeadWorld::observe() { return render(); }

double HeadWorld::yaw() { return impl_->d->qpos[impl_->M->yaw_qpos]; }

double HeadWorld::pitch() const { return impl_->d->qpos[impl_->M->pitch_qpos]; }

void HeadWorld::apply(HeadCommand command) {
  Impl& I = *impl_;
  double target = yaw();
  switch (command) {
    case HeadCommand::MoveLeft: target += I.cfg.yaw_increment; break;
    case HeadCommand::MoveRight: target -= I.cfg.yaw_increment; break;
    case HeadCommand::NoMovement: break;
    default: throw std::invalid_argument("command must be move-left, no-movement or move-right");
  }
  set_yaw_target(target, I.cfg.move_speed_fraction);
  settle();
}

std::optional<GroundTruth> HeadWorld::ground_truth() {
  if (!impl_->object.visible) return GroundTruth{};
  return project_object().centre;
}

void HeadWorld::set_yaw_target(double rad, double fraction_max_speed) {
  Impl& I = *impl_;
  if (!std::isfinite(rad)) bad("yaw target", "finite", rad);
  if (!(fraction_max_speed > 0.0 && fraction_max_speed <= 1.0))
    bad("fraction_max_speed", "in (0, 1]", fraction_max_speed);
  I.yaw.target = I.clamp_yaw(rad);
  I.yaw.speed = fraction_max_speed * I.cfg.max_speed;
}

void HeadWorld::set_pitch_target(double rad, double fraction_max_speed) {
  Impl& I = *impl_;
  if (!std::isfinite(rad)) bad("pitch target", "finite", rad);
  if (!(fraction_max_speed > 0.0 && fraction_max_speed <= 1.0))
    bad("fraction_max_speed", "in (0, 1]", fraction_max_speed);
  I.pitch.target = I.clamp_pitch(rad);
  I.pitch.speed = fraction_max_speed * I.cfg.max_speed;
}

double HeadWorld::yaw_target() const { return impl_->yaw.target; }

void HeadWorld::step(double seconds) {
  Impl& I = *impl_;
  if (!(seconds >= 0.0 && seconds <= 3600.0)) bad("seconds", "in [0, 3600]", seconds);
  const long n = std::lround(seconds / I.m()->opt.timestep);
  for (long i = 0; i < n; ++i) I.step_once();
  I.forward();
}

bool HeadWorld::settle() {
  Impl& I = *impl_;
  const long max_steps = std::lround(I.cfg.settle_timeout / I.m()->opt.timestep);
  bool ok = I.settled();
  for (long i = 0; i < max_steps && !ok; ++i) {
    I.step_once();
    ok = I.settled();
  }
  I.forward();
  return ok;
}

void HeadWorld::set_pose(double yaw, double pitch) {
  if (!std::isfinite(yaw)) bad("yaw", "finite", yaw);
  if (!std::isfinite(pitch)) bad("pitch", "finite", pitch);
  impl_->set_pose(yaw, pitch);
}

std::pair<double, double> HeadWorld::yaw_limits() const { return {impl_->cfg.yaw_min, impl_->cfg.yaw_max}; }
std::pair<double, double> HeadWorld::pitch_limits() const { return {impl_->cfg.pitch_min, impl_->cfg.pitch_max}; }
double HeadWorld::sim_time() const { return impl_->d->time; }

void HeadWorld::place_object(const ObjectSpec& object) {
  validate(object);
  impl_->object = object;
  impl_->sync_object();
  impl_->forward();
}

const ObjectSpec& HeadWorld::object() const { return impl_->object; }

void HeadWorld::set_look(const SceneLook& look) {
  validate(look);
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
  const int w = I.cfg.width, h = I.cfg.height;
  if (out.width != w || out.height != h || out.channels != 3 || out.data.size() != static_cast<std::size_t>(w) * h * 3)
    out = Image(w, h, 3);
  Impl::Current current(I);
  mjv_updateScene(I.m(), I.d, &I.vopt, nullptr, &I.cam, mjCAT_ALL, &I.scn);
  I.style_scene();
  const mjrRect viewport{0, 0, w, h};
  mjr_setBuffer(mjFB_OFFSCREEN, &I.con);
  mjr_render(viewport, &I.scn, &I.con);
  mjr_readPixels(I.rgb.data(), nullptr, viewport, &I.con);
  detail::check_mujoco_warnings("HeadWorld::render", I.d);
  // OpenGL rows are bottom-up; Image rows are top-down.
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  for (int y = 0; y < h; ++y)
    std::memcpy(out.data.data() + static_cast<std::size_t>(y) * row,
                I.rgb.data() + static_cast<std::size_t>(h - 1 - y) * row, row);
}

GroundTruth HeadWorld::project(const std::array<double, 3>& world_point) const {
  return impl_->project(world_point);
}

ObjectProjection HeadWorld::project_object() const {
  const Impl& I = *impl_;
  const ObjectSpec& o = I.object;
  ObjectProjection p;
  p.centre = I.project(o.position);
  // The bounding box of the shape in its own frame (a cylinder's or sphere's box contains it).
  std::array<double, 3> h = o.half_size;
  if (o.shape == ObjectShape::Cylinder) h[1] = h[0];
  if (o.shape == ObjectShape::Sphere) h[1] = h[2] = h[0];
  const double cs = std::cos(o.yaw), sn = std::sin(o.yaw);
  int in_front = 0;
  int left = 0, right = 0, above = 0, below = 0, inside = 0;
  p.u_min = p.v_min = 1e300;
  p.u_max = p.v_max = -1e300;
  for (int k = 0; k < 8; ++k) {
    const double lx = (k & 1 ? 1 : -1) * h[0], ly = (k & 2 ? 1 : -1) * h[1], lz = (k & 4 ? 1 : -1) * h[2];
    const std::array<double, 3> w{o.position[0] + cs * lx - sn * ly, o.position[1] + sn * lx + cs * ly,
                                  o.position[2] + lz};
    const auto c = I.to_camera(w);
    const double depth = -c[2];
    if (depth <= 1e-9) continue;
    ++in_front;
    const double u = 0.5 + c[0] / depth / (2.0 * I.tan_half_fovx);
    const double v = 0.5 - c[1] / depth / (2.0 * I.tan_half_fovy);
    p.u_min = std::min(p.u_min, u);
    p.u_max = std::max(p.u_max, u);
    p.v_min = std::min(p.v_min, v);
    p.v_max = std::max(p.v_max, v);
    left += u < 0.0;
    right += u >= 1.0;
    above += v < 0.0;
    below += v >= 1.0;
    inside += (u >= 0.0 && u < 1.0 && v >= 0.0 && v < 1.0);
  }
  p.all_in_front = in_front == 8;
  p.any_in_front = in_front > 0;
  p.fully_in_view = inside == 8;
  p.fully_out_of_view = !o.visible || in_front == 0 ||
                        (p.all_in_front && (left == 8 || right == 8 || above == 8 || below == 8));
  if (!o.visible) p.centre.cell = Cell::None;
  return p;
}

std::array<double, 3> HeadWorld::unproject(double u, double v, double depth) const {
  const Impl& I = *impl_;
  const mjtNum* pos = I.d->cam_xpos + 3 * I.M->camera;
  const mjtNum* R = I.d->cam_xmat + 9 * I.M->camera;
  const double cx = (u - 0.5) * 2.0 * I.tan_half_fovx * depth;
  const double cy = (0.5 - v) * 2.0 * I.tan_half_fovy * depth;
  const double cz = -depth;
  std::array<double, 3> w{};
  for (int i = 0; i < 3; ++i)
    w[static_cast<std::size_t>(i)] = pos[i] + R[3 * i] * cx + R[3 * i + 1] * cy + R[3 * i + 2] * cz;
  return w;
}

bool HeadWorld::object_collides() const {
  const Impl& I = *impl_;
  const ObjectSpec& o = I.object;
  if (!o.visible) return false;
  std::array<double, 3> h = o.half_size;
  if (o.shape == ObjectShape::Cylinder) h[1] = h[0];
  if (o.shape == ObjectShape::Sphere) h[1] = h[2] = h[0];
  const double cs = std::fabs(std::cos(o.yaw)), sn = std::fabs(std::sin(o.yaw));
  const double ex[3] = {cs * h[0] + sn * h[1], sn * h[0] + cs * h[1], h[2]};
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = o.position[static_cast<std::size_t>(k)] - ex[k];
    hi[k] = o.position[static_cast<std::size_t>(k)] + ex[k];
  }
  if (lo[2] < 0.0) return true;
  const mjModel* m = I.m();
  auto overlaps = [&](int g, bool down_to_floor) {
    const mjtNum* p = I.d->geom_xpos + 3 * g;
    const mjtNum* R = I.d->geom_xmat + 9 * g;
    const mjtNum* s = m->geom_size + 3 * g;
    for (int k = 0; k < 3; ++k) {
      const double e = std::fabs(R[3 * k]) * s[0] + std::fabs(R[3 * k + 1]) * s[1] + std::fabs(R[3 * k + 2]) * s[2];
      double glo = p[k] - e;
      const double ghi = p[k] + e;
      if (down_to_floor && k == 2) glo = 0.0;
      if (hi[k] <= glo || lo[k] >= ghi) return false;
    }
    return true;
  };
  if (overlaps(I.M->table_geom, true)) return true;
  for (int g : I.M->backdrop_geoms)
    if (overlaps(g, false)) return true;
  return false;
}

bool HeadWorld::object_occluded() const {
  const Impl& I = *impl_;
  if (!I.object.visible) return false;
  const mjtNum* cam = I.d->cam_xpos + 3 * I.M->camera;
  mjtNum pnt[3] = {cam[0], cam[1], cam[2]};
  mjtNum vec[3];
  double dist = 0;
  for (int k = 0; k < 3; ++k) {
    vec[k] = I.object.position[static_cast<std::size_t>(k)] - cam[k];
    dist += vec[k] * vec[k];
  }
  dist = std::sqrt(dist);
  if (dist <= 0) return false;
  for (auto& x : vec) x /= dist;
  // Groups 0-2 only: the robot's own geoms (group 3) and the object's model geom are skipped.
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};
  int hit = -1;
  const mjtNum at = mj_ray(I.m(), I.d, pnt, vec, groups, 1, I.M->object_body, &hit);
  return at >= 0 && at < dist;
}

std::array<double, 3> HeadWorld::camera_position() const {
  const mjtNum* pos = impl_->d->cam_xpos + 3 * impl_->M->camera;
  return {pos[0], pos[1], pos[2]};
}

const HeadWorldConfig& HeadWorld::config() const { return impl_->cfg; }

}  // namespace anv1
