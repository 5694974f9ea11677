// MuJoCo's renderer behind HeadWorld::render (see scene_renderer.hpp).
#include "scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "mujoco_errors.hpp"
#include "room_textures.hpp"

namespace anv1::head_detail {

namespace {
// The look's photo for slot k (kPhotoSlotNames order).
const std::shared_ptr<const Image>* slot_photo(const SurfacePhotos& photos, std::size_t k) {
  const std::array<const std::shared_ptr<const Image>*, RenderProcess::kPhotoSlots> slots{
      &photos.backdrop, &photos.table, &photos.floor, &photos.object};
  return slots[k];
}

// The scene's copy of model light `key`, or -1 when it is off. mjvLight names no model light:
// mjv_updateScene lists the headlight (when active) first, then the model's active lights in model
// order, with each one's global position and direction, which confirm the match.
int key_scene_light(const mjModel* m, const mjData* d, const mjvScene& scn, int key) {
  if (key < 0 || !m->light_active[key]) return -1;
  int k = m->vis.headlight.active ? 1 : 0;
  for (int i = 0; i < key; ++i) k += m->light_active[i] ? 1 : 0;
  auto same = [&](int s) {
    const mjvLight& L = scn.lights[s];
    for (int c = 0; c < 3; ++c)
      if (L.pos[c] != static_cast<float>(d->light_xpos[3 * key + c]) ||
          L.dir[c] != static_cast<float>(d->light_xdir[3 * key + c]))
        return false;
    return !L.headlight;
  };
  if (k < scn.nlight && same(k)) return k;
  for (int s = 0; s < scn.nlight; ++s)  // another MuJoCo's order: the light with the key's pose
    if (same(s)) return s;
  return -1;
}
}  // namespace

SceneRenderer::Scene::~Scene() {
  if (made) mjv_freeScene(&scn);
}

SceneRenderer::SceneRenderer(const HeadModel::Impl& model, const RenderSettings& settings)
    : model_(model), settings_(settings) {
  const mjModel* m = model_.m;
  mjv_defaultScene(&scene_.scn);
  mjv_makeScene(m, &scene_.scn, 200);
  scene_.made = true;
  mjv_defaultOption(&vopt_);
  for (int g = 3; g < mjNGROUP; ++g) vopt_.geomgroup[g] = 0;  // the robot's own body
  mjv_defaultCamera(&cam_);
  cam_.type = mjCAMERA_FIXED;
  cam_.fixedcamid = model_.camera;
  scene_.scn.flags[mjRND_SHADOW] = settings_.shadows ? 1 : 0;
  scene_.scn.flags[mjRND_SKYBOX] = 0;
  scene_.scn.flags[mjRND_REFLECTION] = 0;
  // mjr_makeContext sizes the offscreen buffer and its multisampling from the model; a shallow
  // copy with those two settings changed leaves the shared model untouched (it is only read).
  mjModel& sized = sized_;
  sized = *m;
  sized.vis.global.offwidth = std::max(settings_.width, 8);
  sized.vis.global.offheight = std::max(settings_.height, 8);
  sized.vis.quality.offsamples = settings_.antialias ? 4 : 0;
  // No shadow map unless shadows are on: allocating it is most of a context's creation time.
  if (!settings_.shadows) sized.vis.quality.shadowsize = 0;
  // The generated room patterns go into the copy's texture pixels, uploaded by mjr_makeContext.
  for (int t = 1; t < kNumSurfaceTextures; ++t) {
    const auto st = static_cast<SurfaceTexture>(t);
    if (!generated_room_texture(st)) continue;
    const int id = mj_name2id(m, mjOBJ_TEXTURE, (std::string("room_") + surface_texture_name(st)).c_str());
    if (id < 0 || m->tex_type[id] != mjTEXTURE_2D) continue;
    if (tex_rgb_.empty()) tex_rgb_.assign(m->tex_rgb, m->tex_rgb + m->ntexdata);  // ntexdata counts bytes
    fill_room_texture(st, m->tex_width[id], m->tex_height[id], tex_rgb_.data() + m->tex_adr[id]);
  }
  // The photo slots are filled per look (photos_to_upload) from the same copy of the pixels.
  if (tex_rgb_.empty() && std::any_of(model_.photo_material.begin(), model_.photo_material.end(),
                                      [](int mat) { return mat >= 0; }))
    tex_rgb_.assign(m->tex_rgb, m->tex_rgb + m->ntexdata);
  if (!tex_rgb_.empty()) sized.tex_rgb = tex_rgb_.data();
  for (std::size_t k = 0; k < photo_textures_.size(); ++k)
    photo_textures_[k] = model_.photo_material[k] < 0 ? -1 : m->mat_texid[model_.photo_material[k]];
  start_process();
}

void SceneRenderer::start_process() {
  process_.reset();
  uploaded_ = {};  // a new process holds the model's own pixels
  process_ = std::make_unique<RenderProcess>(&sized_, photo_textures_, settings_.width, settings_.height,
                                             scene_.scn.maxgeom);
}

void SceneRenderer::render(mjData* d, const ObjectSpec& object, const SceneLook& look, Image& out) {
  const int w = settings_.width, h = settings_.height;
  if (out.width != w || out.height != h || out.channels != 3 || out.data.size() != static_cast<std::size_t>(w) * h * 3)
    out = Image(w, h, 3);
  mjv_updateScene(model_.m, d, &vopt_, nullptr, &cam_, mjCAT_ALL, &scene_.scn);
  style(d, object, look);
  if (!process_->owned()) start_process();  // the process was forked: its render process is not ours
  const unsigned upload = photos_to_upload(look.photos);
  const unsigned char* rgb = process_->draw(scene_.scn, upload);
  for (std::size_t k = 0; k < uploaded_.size(); ++k)
    if (upload & (1u << k)) uploaded_[k] = *slot_photo(look.photos, k);
  detail::check_mujoco_warnings("HeadWorld::render", d);
  // OpenGL rows are bottom-up; Image rows are top-down.
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  for (int y = 0; y < h; ++y)
    std::memcpy(out.data.data() + static_cast<std::size_t>(y) * row, rgb + static_cast<std::size_t>(h - 1 - y) * row,
                row);
}

// Applies the object and the look to the abstract scene that mjv_updateScene built from the model.
void SceneRenderer::style(const mjData* d, const ObjectSpec& object, const SceneLook& look) {
  const mjModel* mm = model_.m;
  mjvScene& scn = scene_.scn;
  for (int i = 0; i < scn.ngeom;) {
    mjvGeom& g = scn.geoms[i];
    if (g.objtype == mjOBJ_GEOM && g.objid == model_.object_geom) {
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
      const int mat_id = model_.texture_material[static_cast<std::size_t>(object.texture)];
      if (look.photos.object) {
        // photo_object's repeat (1 in the built-in MJCF) across the object's largest side.
        const double side = 2.0 * std::max({h[0], h[1], h[2]});
        photo(g, 3, 1.0 / side);
      } else if (mat_id >= 0) {
        g.texid = mm->mat_texid[mat_id];
        g.texuniform = mm->mat_texuniform[mat_id];
        g.texrepeat[0] = mm->mat_texrepeat[2 * mat_id];
        g.texrepeat[1] = mm->mat_texrepeat[2 * mat_id + 1];
      } else {
        g.texid = -1;
      }
    } else if (g.objtype == mjOBJ_GEOM && g.objid == model_.table_geom) {
      for (int k = 0; k < 3; ++k) g.rgba[k] = static_cast<float>(look.table_rgb[static_cast<std::size_t>(k)]);
      if (look.photos.table) photo(g, 1, look.texture_repeat);
      else pattern(g, look.table_texture, look.texture_repeat);
    } else if (g.objtype == mjOBJ_GEOM && std::find(model_.backdrop_geoms.begin(), model_.backdrop_geoms.end(),
                                                    g.objid) != model_.backdrop_geoms.end()) {
      for (int k = 0; k < 3; ++k) g.rgba[k] = static_cast<float>(look.backdrop_rgb[static_cast<std::size_t>(k)]);
      if (look.photos.backdrop) photo(g, 0, look.texture_repeat);
      else pattern(g, look.backdrop_texture, look.texture_repeat);
    } else if (g.objtype == mjOBJ_GEOM && g.objid == model_.floor_geom &&
               (look.floor_texture != SurfaceTexture::None || look.photos.floor)) {
      for (int k = 0; k < 3; ++k) g.rgba[k] = static_cast<float>(look.floor_rgb[static_cast<std::size_t>(k)]);
      if (look.photos.floor) photo(g, 2, look.texture_repeat);
      else pattern(g, look.floor_texture, look.texture_repeat);
    }
    ++i;
  }
  add_clutter(look.clutter);
  // The key light only: the MJCF's other lights (and the headlight) keep the look their author gave.
  if (const int key = key_scene_light(model_.m, d, scn, model_.key_light); key >= 0) {
    mjvLight& L = scn.lights[key];
    const double ce = std::cos(look.light_elevation), se = std::sin(look.light_elevation);
    L.dir[0] = static_cast<float>(ce * std::cos(look.light_azimuth));
    L.dir[1] = static_cast<float>(ce * std::sin(look.light_azimuth));
    L.dir[2] = static_cast<float>(-se);
    for (int k = 0; k < 3; ++k) {
      L.diffuse[k] = static_cast<float>(look.light_intensity * look.light_rgb[static_cast<std::size_t>(k)]);
      L.ambient[k] = static_cast<float>(look.ambient);
    }
    L.castshadow = settings_.shadows ? 1 : 0;
  }
  // The configured field of view (the model's camera fovy is overridden).
  for (int k = 0; k < 2; ++k) {
    mjvGLCamera& c = scn.camera[k];
    c.frustum_top = static_cast<float>(c.frustum_near * settings_.tan_half_fovy);
    c.frustum_bottom = -c.frustum_top;
    c.frustum_center = 0.0f;
  }
}

// Puts room pattern `t` on `g` (None: leaves it as the model has it).
void SceneRenderer::pattern(mjvGeom& g, SurfaceTexture t, double repeat_scale) const {
  if (t == SurfaceTexture::None) return;
  const int mat_id = model_.room_material[static_cast<std::size_t>(t)];
  if (mat_id < 0)
    throw MujocoError(std::string("the MJCF has no material 'room_") + surface_texture_name(t) +
                      "' for the look's surface texture");
  const mjModel* mm = model_.m;
  apply_material(g, mat_id, mm->mat_texrepeat[2 * mat_id] * repeat_scale,
                 mm->mat_texrepeat[2 * mat_id + 1] * repeat_scale);
}

// Puts the photo of slot `slot` (kPhotoSlotNames order) on `g`, at its material's repeat times
// `repeat_scale`; the slot's pixels are the look's photo (photos_to_upload).
void SceneRenderer::photo(mjvGeom& g, std::size_t slot, double repeat_scale) const {
  const int mat_id = model_.photo_material[slot];
  if (mat_id < 0)
    throw MujocoError(std::string("the MJCF has no material '") + HeadModel::Impl::kPhotoSlotNames[slot] +
                      "' for the look's photo");
  const mjModel* mm = model_.m;
  apply_material(g, mat_id, mm->mat_texrepeat[2 * mat_id] * repeat_scale,
                 mm->mat_texrepeat[2 * mat_id + 1] * repeat_scale);
}

// Points `g` at material `mat_id`'s 2-D texture. MuJoCo maps a 2-D texture on a box through the box's
// own x and y, so a wall (thin along one of them) would show stripes: the box is re-expressed with its
// thinnest axis as local z, the same solid, so that its broad faces take the pattern in both directions.
void SceneRenderer::apply_material(mjvGeom& g, int mat_id, double repeat_x, double repeat_y) const {
  const mjModel* mm = model_.m;
  g.texid = mm->mat_texid[mat_id];
  g.texuniform = 1;
  g.texrepeat[0] = static_cast<float>(repeat_x);
  g.texrepeat[1] = static_cast<float>(repeat_y);
  if (g.type != mjGEOM_BOX) return;
  int thin = 0;
  for (int k = 1; k < 3; ++k)
    if (g.size[k] < g.size[thin]) thin = k;
  if (thin == 2) return;
  const int a = thin == 0 ? 1 : 0, b = thin == 2 ? 1 : 2;
  const float size[3] = {g.size[a], g.size[b], g.size[thin]};
  float mat[9];
  // mat is row-major (world = mat * local): column c is local axis c in the world. The new axes
  // (a, b, thin) keep a right-handed frame: for thin = 1 the order (0, 2, 1) flips it, so negate z.
  const float flip = thin == 1 ? -1.0f : 1.0f;
  for (int r = 0; r < 3; ++r) {
    mat[3 * r + 0] = g.mat[3 * r + a];
    mat[3 * r + 1] = g.mat[3 * r + b];
    mat[3 * r + 2] = flip * g.mat[3 * r + thin];
  }
  std::memcpy(g.size, size, sizeof(size));
  std::memcpy(g.mat, mat, sizeof(mat));
}

// Copies each of the look's photos that the GL side does not hold yet into the render process's memory
// for its slot, and returns those slots (bit k: slot k) for the draw to upload.
unsigned SceneRenderer::photos_to_upload(const SurfacePhotos& photos) {
  unsigned upload = 0;
  for (std::size_t k = 0; k < uploaded_.size(); ++k) {
    const std::shared_ptr<const Image>& p = *slot_photo(photos, k);
    if (!p || p == uploaded_[k] || photo_textures_[k] < 0) continue;
    if (p->data.size() != process_->photo_bytes(k))
      throw MujocoError(std::string("a ") + std::to_string(p->width) + "x" + std::to_string(p->height) +
                        " photo for the texture of '" + HeadModel::Impl::kPhotoSlotNames[k] + "' (" +
                        std::to_string(process_->photo_bytes(k)) + " bytes)");
    std::memcpy(process_->photo_pixels(k), p->data.data(), p->data.size());
    upload |= 1u << k;
  }
  return upload;
}

// Appends the look's clutter to the scene as decoration geoms (no model element behind them).
void SceneRenderer::add_clutter(const std::vector<ClutterSpec>& clutter) {
  mjvScene& scn = scene_.scn;
  for (const ClutterSpec& c : clutter) {
    if (scn.ngeom >= scn.maxgeom) throw MujocoError("the scene has no room for the look's clutter");
    int type = mjGEOM_BOX;
    mjtNum size[3] = {c.half_size[0], c.half_size[1], c.half_size[2]};
    switch (c.shape) {
      case ClutterShape::Box: break;
      case ClutterShape::Cylinder: type = mjGEOM_CYLINDER; size[1] = size[0]; break;
      case ClutterShape::Capsule: type = mjGEOM_CAPSULE; size[1] = size[0]; break;
      case ClutterShape::Ellipsoid: type = mjGEOM_ELLIPSOID; break;
    }
    const mjtNum pos[3] = {c.position[0], c.position[1], c.position[2]};
    const mjtNum cs = std::cos(c.yaw), sn = std::sin(c.yaw);
    const mjtNum mat[9] = {cs, -sn, 0, sn, cs, 0, 0, 0, 1};
    const float rgba[4] = {static_cast<float>(c.rgb[0]), static_cast<float>(c.rgb[1]), static_cast<float>(c.rgb[2]),
                           1.0f};
    mjvGeom& g = scn.geoms[scn.ngeom++];
    mjv_initGeom(&g, type, size, pos, mat, rgba);
    g.category = mjCAT_DECOR;
  }
}

}  // namespace anv1::head_detail
