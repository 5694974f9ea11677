// HeadModel: loads the MJCF scene and binds the names the library looks up (see head_model.hpp).
#include "head_model.hpp"

#include <cstring>
#include <memory>
#include <string>

#include "mujoco_errors.hpp"

namespace anv1 {

HeadModel::HeadModel() : impl_(std::make_unique<Impl>()) {}
HeadModel::~HeadModel() = default;

double HeadModel::timestep() const { return impl_->m->opt.timestep; }

std::pair<double, double> HeadModel::joint_yaw_range() const {
  const mjModel* m = impl_->m;
  return {m->jnt_range[2 * impl_->yaw_joint], m->jnt_range[2 * impl_->yaw_joint + 1]};
}

namespace {

// Parses and compiles the MJCF text (through a MuJoCo VFS) or file; `what` names it in errors.
mjModel* load_mjcf(const std::string& xml, const std::string& path, const std::string& what) {
  char err[1024] = {0};
  mjModel* m = nullptr;
  if (!xml.empty()) {
    // mjVFS is about 2 MB: on the heap, never the stack.
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "anv1_head_world.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
      throw MujocoError("cannot stage the MJCF text in a MuJoCo VFS");
    const int idx = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
    m = mj_loadXML(name, vfs.get(), err, sizeof(err));
    mj_deleteVFS(vfs.get());
  } else {
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  }
  if (!m) throw MujocoError("cannot load " + what + ": " + (err[0] ? err : "unknown MuJoCo error"));
  return m;
}

}  // namespace

std::shared_ptr<const HeadModel> HeadModel::load(const std::string& mjcf_xml, const std::string& mjcf_path) {
  detail::install_mujoco_handlers();
  std::shared_ptr<HeadModel> hm(new HeadModel());
  Impl& I = *hm->impl_;
  const std::string& xml = mjcf_xml.empty() && mjcf_path.empty() ? head_world_builtin_mjcf() : mjcf_xml;
  const std::string what = xml.empty() ? "'" + mjcf_path + "'" : std::string("the MJCF text");
  I.m = load_mjcf(xml, mjcf_path, what);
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
  I.floor_geom = mj_name2id(m, mjOBJ_GEOM, "floor");
  I.room_material.fill(-1);
  for (int t = 1; t < kNumSurfaceTextures; ++t)
    I.room_material[static_cast<std::size_t>(t)] =
        mj_name2id(m, mjOBJ_MATERIAL, (std::string("room_") + surface_texture_name(static_cast<SurfaceTexture>(t))).c_str());
  for (std::size_t k = 0; k < I.photo_material.size(); ++k) {
    const int mat = mj_name2id(m, mjOBJ_MATERIAL, Impl::kPhotoSlotNames[k]);
    if (mat < 0) continue;
    const int tex = m->mat_texid[mat];
    if (tex < 0 || m->tex_type[tex] != mjTEXTURE_2D || m->tex_width[tex] != kPhotoTextureSide ||
        m->tex_height[tex] != kPhotoTextureSide)
      throw MujocoError("the MJCF (" + what + ") material '" + Impl::kPhotoSlotNames[k] + "' must have a 2-D " +
                        std::to_string(kPhotoTextureSide) + "x" + std::to_string(kPhotoTextureSide) + " texture");
    I.photo_material[k] = mat;
  }
  return hm;
}

}  // namespace anv1
