#pragma once
// Private to src/env/head: the GL side of one world's renderer, an OSMesa context with MuJoCo's GL
// resources for the model. It lives in the world's render process (render_process.hpp), whose only
// thread keeps the context current for the canvas's whole life.

#include <mujoco/mujoco.h>

#include "osmesa_context.hpp"

namespace anv1::head_detail {

class GlCanvas {
 public:
  /// Makes the context and uploads `sized` (the model with the renderer's offscreen size, sampling and
  /// texture pixels). Throws MujocoError when the offscreen framebuffer cannot be had or is smaller
  /// than width x height.
  GlCanvas(const mjModel* sized, int width, int height);
  ~GlCanvas();
  GlCanvas(const GlCanvas&) = delete;
  GlCanvas& operator=(const GlCanvas&) = delete;

  /// Uploads texture `tex` from `m`'s pixels (mjr_uploadTexture).
  void upload_texture(const mjModel* m, int tex);
  /// Draws `scn` and reads the width x height RGB image back into `rgb`, rows bottom-up as GL gives them.
  void draw(mjvScene& scn, unsigned char* rgb);

 private:
  int width_, height_;
  OsmesaContext gl_;  // declared before what lives in it, so destroyed after
  mjrContext con_;
  bool made_ = false;
};

}  // namespace anv1::head_detail
