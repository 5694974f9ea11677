#pragma once
// Private to src/env/head: an mjvScene as flat bytes, the form in which a world's abstract scene reaches
// its render process (render_process.hpp). The layout is fixed by the model and the scene's geom
// capacity, so both processes size it once, before anything is copied; copying the whole struct (not a
// chosen list of fields) keeps every setting mjr_render reads, including ones a later restyle adds.

#include <mujoco/mujoco.h>

#include <cstddef>

namespace anv1::head_detail {

/// Bytes that hold any scene made by mjv_makeScene(m, &scn, maxgeom): the struct, maxgeom geoms and the
/// model's skins.
std::size_t scene_copy_size(const mjModel* m, int maxgeom);

/// Writes `scn` (made for `m`) into `dst`, which holds scene_copy_size(m, scn.maxgeom) bytes: the
/// struct, its ngeom geoms and its skins' vertices and normals. Pointers are written as they are and
/// never read back.
void write_scene(const mjvScene& scn, const mjModel* m, unsigned char* dst);

/// Makes `scn` (made by mjv_makeScene for the same model) hold what write_scene wrote, keeping its own
/// buffers and capacity. Throws MujocoError when the bytes hold more geoms than `scn` has room for or
/// skins of another model.
void read_scene(const unsigned char* src, const mjModel* m, mjvScene& scn);

}  // namespace anv1::head_detail
