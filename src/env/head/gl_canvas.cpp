// The GL side of a world's renderer (see gl_canvas.hpp).
#include "gl_canvas.hpp"

#include "anv1/env/head_world.hpp"

namespace anv1::head_detail {

GlCanvas::GlCanvas(const mjModel* sized, int width, int height) : width_(width), height_(height), gl_(width, height) {
  // The context is current: MuJoCo loads the GL functions in mjr_makeContext.
  mjr_defaultContext(&con_);
  mjr_makeContext(sized, &con_, mjFONTSCALE_50);
  made_ = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&con_);
    throw MujocoError("no offscreen framebuffer in the GL context");
  }
  if (con_.offWidth < width_ || con_.offHeight < height_) {
    mjr_freeContext(&con_);
    throw MujocoError("offscreen framebuffer smaller than the image");
  }
}

GlCanvas::~GlCanvas() {
  if (made_) mjr_freeContext(&con_);
}

void GlCanvas::upload_texture(const mjModel* m, int tex) { mjr_uploadTexture(m, &con_, tex); }

void GlCanvas::draw(mjvScene& scn, unsigned char* rgb) {
  const mjrRect viewport{0, 0, width_, height_};
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  mjr_render(viewport, &scn, &con_);
  mjr_readPixels(rgb, nullptr, viewport, &con_);
}

}  // namespace anv1::head_detail
