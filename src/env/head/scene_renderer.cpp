// MuJoCo's renderer behind HeadWorld::render (see scene_renderer.hpp).
#include "scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "mujoco_errors.hpp"

namespace anv1::head_detail {

namespace {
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

SceneRenderer::GlResources::~GlResources() {
  if (!made) return;
  gl.try_make_current();
  mjr_freeContext(&con);
  OsmesaContext::release();
}

SceneRenderer::SceneRenderer(const HeadModel::Impl& model, const RenderSettings& settings)
    : model_(model), settings_(settings), gl_(settings.width, settings.height), resources_(gl_) {
  const mjModel* m = model_.m;
  // Current before mjr_makeContext: MuJoCo loads the GL functions there.
  OsmesaContext::Current current(gl_);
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
  mjModel sized = *m;
  sized.vis.global.offwidth = std::max(settings_.width, 8);
  sized.vis.global.offheight = std::max(settings_.height, 8);
  sized.vis.quality.offsamples = settings_.antialias ? 4 : 0;
  // No shadow map unless shadows are on: allocating it is most of a context's creation time.
  if (!settings_.shadows) sized.vis.quality.shadowsize = 0;
  mjrContext& con = resources_.con;
  mjr_defaultContext(&con);
  mjr_makeContext(&sized, &con, mjFONTSCALE_50);
  resources_.made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  if (con.currentBuffer != mjFB_OFFSCREEN) throw MujocoError("no offscreen framebuffer in the GL context");
  if (con.offWidth < settings_.width || con.offHeight < settings_.height)
    throw MujocoError("offscreen framebuffer smaller than the image");
  rgb_.assign(static_cast<std::size_t>(settings_.width) * settings_.height * 3, 0);
}

void SceneRenderer::render(mjData* d, const ObjectSpec& object, const SceneLook& look, Image& out) {
  const int w = settings_.width, h = settings_.height;
  if (out.width != w || out.height != h || out.channels != 3 || out.data.size() != static_cast<std::size_t>(w) * h * 3)
    out = Image(w, h, 3);
  OsmesaContext::Current current(gl_);
  mjv_updateScene(model_.m, d, &vopt_, nullptr, &cam_, mjCAT_ALL, &scene_.scn);
  style(d, object, look);
  const mjrRect viewport{0, 0, w, h};
  mjr_setBuffer(mjFB_OFFSCREEN, &resources_.con);
  mjr_render(viewport, &scene_.scn, &resources_.con);
  mjr_readPixels(rgb_.data(), nullptr, viewport, &resources_.con);
  detail::check_mujoco_warnings("HeadWorld::render", d);
  // OpenGL rows are bottom-up; Image rows are top-down.
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  for (int y = 0; y < h; ++y)
    std::memcpy(out.data.data() + static_cast<std::size_t>(y) * row,
                rgb_.data() + static_cast<std::size_t>(h - 1 - y) * row, row);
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
      if (mat_id >= 0) {
        g.texid = mm->mat_texid[mat_id];
        g.texuniform = mm->mat_texuniform[mat_id];
        g.texrepeat[0] = mm->mat_texrepeat[2 * mat_id];
        g.texrepeat[1] = mm->mat_texrepeat[2 * mat_id + 1];
      } else {
        g.texid = -1;
      }
    } else if (g.objtype == mjOBJ_GEOM && g.objid == model_.table_geom) {
      for (int k = 0; k < 3; ++k) g.rgba[k] = static_cast<float>(look.table_rgb[static_cast<std::size_t>(k)]);
    } else if (g.objtype == mjOBJ_GEOM && std::find(model_.backdrop_geoms.begin(), model_.backdrop_geoms.end(),
                                                    g.objid) != model_.backdrop_geoms.end()) {
      for (int k = 0; k < 3; ++k) g.rgba[k] = static_cast<float>(look.backdrop_rgb[static_cast<std::size_t>(k)]);
    }
    ++i;
  }
  // The key light only: the MJCF's other lights (and the headlight) keep the look their author gave.
  if (const int key = key_scene_light(model_.m, d, scn, model_.key_light); key >= 0) {
    mjvLight& L = scn.lights[key];
    const double ce = std::cos(look.light_elevation), se = std::sin(look.light_elevation);
    L.dir[0] = static_cast<float>(ce * std::cos(look.light_azimuth));
    L.dir[1] = static_cast<float>(ce * std::sin(look.light_azimuth));
    L.dir[2] = static_cast<float>(-se);
    for (int k = 0; k < 3; ++k) {
      L.diffuse[k] = static_cast<float>(look.light_intensity);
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

}  // namespace anv1::head_detail
