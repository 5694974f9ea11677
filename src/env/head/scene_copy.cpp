// An mjvScene as flat bytes (see scene_copy.hpp).
#include "scene_copy.hpp"

#include <cstring>
#include <string>

#include "anv1/env/head_world.hpp"

namespace anv1::head_detail {

namespace {
// mjv_makeScene sizes each skin array by the model: three ints per skin, three floats per skin vertex.
std::size_t skin_ints(const mjModel* m) { return 3 * static_cast<std::size_t>(m->nskin); }
std::size_t skin_floats(const mjModel* m) { return 3 * static_cast<std::size_t>(m->nskinvert); }
}  // namespace

std::size_t scene_copy_size(const mjModel* m, int maxgeom) {
  return sizeof(mjvScene) + static_cast<std::size_t>(maxgeom) * sizeof(mjvGeom) + skin_ints(m) * sizeof(int) +
         2 * skin_floats(m) * sizeof(float);
}

void write_scene(const mjvScene& scn, const mjModel* m, unsigned char* dst) {
  std::memcpy(dst, &scn, sizeof(mjvScene));
  dst += sizeof(mjvScene);
  std::memcpy(dst, scn.geoms, static_cast<std::size_t>(scn.ngeom) * sizeof(mjvGeom));
  dst += static_cast<std::size_t>(scn.maxgeom) * sizeof(mjvGeom);
  if (m->nskin == 0) return;
  const std::size_t n = static_cast<std::size_t>(m->nskin) * sizeof(int);
  std::memcpy(dst, scn.skinfacenum, n);
  std::memcpy(dst + n, scn.skinvertadr, n);
  std::memcpy(dst + 2 * n, scn.skinvertnum, n);
  dst += 3 * n;
  const std::size_t v = skin_floats(m) * sizeof(float);
  std::memcpy(dst, scn.skinvert, v);
  std::memcpy(dst + v, scn.skinnormal, v);
}

void read_scene(const unsigned char* src, const mjModel* m, mjvScene& scn) {
  mjvScene in;
  std::memcpy(&in, src, sizeof(mjvScene));
  src += sizeof(mjvScene);
  if (in.ngeom < 0 || in.ngeom > scn.maxgeom || in.maxgeom != scn.maxgeom)
    throw MujocoError("a scene of " + std::to_string(in.ngeom) + " geoms (capacity " + std::to_string(in.maxgeom) +
                      ") cannot be drawn by a renderer made for " + std::to_string(scn.maxgeom));
  if (in.nskin != m->nskin)
    throw MujocoError("a scene with " + std::to_string(in.nskin) + " skins for a model with " +
                      std::to_string(m->nskin));
  // Everything but the buffers, which stay this scene's own.
  in.geoms = scn.geoms;
  in.geomorder = scn.geomorder;
  in.skinfacenum = scn.skinfacenum;
  in.skinvertadr = scn.skinvertadr;
  in.skinvertnum = scn.skinvertnum;
  in.skinvert = scn.skinvert;
  in.skinnormal = scn.skinnormal;
  scn = in;
  std::memcpy(scn.geoms, src, static_cast<std::size_t>(scn.ngeom) * sizeof(mjvGeom));
  src += static_cast<std::size_t>(scn.maxgeom) * sizeof(mjvGeom);
  if (m->nskin == 0) return;
  const std::size_t n = static_cast<std::size_t>(m->nskin) * sizeof(int);
  std::memcpy(scn.skinfacenum, src, n);
  std::memcpy(scn.skinvertadr, src + n, n);
  std::memcpy(scn.skinvertnum, src + 2 * n, n);
  src += 3 * n;
  const std::size_t v = skin_floats(m) * sizeof(float);
  std::memcpy(scn.skinvert, src, v);
  std::memcpy(scn.skinnormal, src + v, v);
}

}  // namespace anv1::head_detail
