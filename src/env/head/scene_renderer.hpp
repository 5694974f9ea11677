#pragma once
// Private to src/env/head: draws a HeadWorld's camera view with MuJoCo's renderer in its own OSMesa
// context, restyling the model's scene per frame with the world's object and look.

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <vector>

#include "anv1/core/image.hpp"
#include "anv1/env/head_scene.hpp"
#include "head_model.hpp"
#include "osmesa_context.hpp"

namespace anv1::head_detail {

/// What the renderer needs of a HeadWorldConfig.
struct RenderSettings {
  int width = 64, height = 64;
  bool shadows = false, antialias = false;
  double tan_half_fovy = 0.0;  ///< replaces the MJCF camera's own field of view
};

class SceneRenderer {
 public:
  /// Makes the GL context, MuJoCo's abstract scene and its GL resources for `model` (which must
  /// outlive the renderer). Throws MujocoError when the offscreen framebuffer cannot be had.
  SceneRenderer(const HeadModel::Impl& model, const RenderSettings& settings);
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Renders `d`'s state, with `object` and `look` in place of the model's, into `out` (resized to
  /// width x height RGB when needed), rows top-down.
  void render(mjData* d, const ObjectSpec& object, const SceneLook& look, Image& out);

 private:
  // Each owner frees what it made, also when the constructor throws half-way.
  struct Scene {
    mjvScene scn;
    bool made = false;
    ~Scene();
  };
  struct GlResources {
    explicit GlResources(OsmesaContext& c) : gl(c) {}
    ~GlResources();  // frees in its own context
    OsmesaContext& gl;
    mjrContext con;
    bool made = false;
  };

  void style(const mjData* d, const ObjectSpec& object, const SceneLook& look);
  void pattern(mjvGeom& g, SurfaceTexture t, double repeat_scale) const;
  void photo(mjvGeom& g, std::size_t slot, double repeat_scale) const;
  void apply_material(mjvGeom& g, int mat_id, double repeat_x, double repeat_y) const;
  void upload_photos(const SurfacePhotos& photos);  // in the GL context, under gl_mutex
  void add_clutter(const std::vector<ClutterSpec>& clutter);

  const HeadModel::Impl& model_;
  RenderSettings settings_;
  OsmesaContext gl_;  // declared before what lives in it, so destroyed after
  Scene scene_;
  GlResources resources_;
  mjvCamera cam_;
  mjvOption vopt_;
  std::vector<unsigned char> rgb_;  // bottom-up, as read back
  std::vector<mjtByte> tex_rgb_;    // the model's texture pixels with the generated room patterns
  // The photo in each photo_ slot's texture on the GL side; held, so that its address cannot be reused
  // by another photo while it stands for the uploaded pixels.
  std::array<std::shared_ptr<const Image>, 4> uploaded_;
};

}  // namespace anv1::head_detail
