#pragma once
// Private to src/env/head: the room patterns the library generates itself (wood grain, bricks,
// poster-like blobs, stripes, clouds, framed patches) into the MJCF's placeholder textures
// room_<pattern name>.

#include <cstdint>

#include "anv1/env/head_scene.hpp"

namespace anv1::head_detail {

/// True for the patterns fill_room_texture draws (Wood, Bricks, Blobs, Stripes, Clouds, Patches).
bool generated_room_texture(SurfaceTexture t);

/// Writes pattern `t` (a generated one) as width x height RGB bytes into `rgb`: grey levels in
/// [0.3, 1] that the surface colour tints, periodic in both directions so that repeats tile without
/// seams. A pure function of (t, width, height).
void fill_room_texture(SurfaceTexture t, int width, int height, std::uint8_t* rgb);

}  // namespace anv1::head_detail
