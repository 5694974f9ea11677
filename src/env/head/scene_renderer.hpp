#pragma once
// Private to src/env/head: draws a HeadWorld's camera view with MuJoCo's renderer, restyling the model's
// scene per frame with the world's object and look. The abstract scene is built here, in the world's
// thread; the GL drawing happens in the world's render process (render_process.hpp).

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <vector>

#include "anv1/core/image.hpp"
#include "anv1/env/head_scene.hpp"
#include "head_model.hpp"
#include "render_process.hpp"

namespace anv1::head_detail {

/// What the renderer needs of a HeadWorldConfig.
struct RenderSettings {
  int width = 64, height = 64;
  bool shadows = false, antialias = false;
  double tan_half_fovy = 0.0;  ///< replaces the MJCF camera's own field of view
};

class SceneRenderer {
 public:
  /// Makes MuJoCo's abstract scene for `model` (which must outlive the renderer) and starts the render
  /// process with its GL resources. Throws MujocoError when the offscreen framebuffer cannot be had or
  /// the process cannot be started.
  SceneRenderer(const HeadModel::Impl& model, const RenderSettings& settings);
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Renders `d`'s state, with `object` and `look` in place of the model's, into `out` (resized to
  /// width x height RGB when needed), rows top-down. In a process forked from the one that made the
  /// renderer, first starts a render process of that process's own.
  void render(mjData* d, const ObjectSpec& object, const SceneLook& look, Image& out);

  /// The render process's id (for tests).
  pid_t render_pid() const { return process_->pid(); }

 private:
  // Each owner frees what it made, also when the constructor throws half-way.
  struct Scene {
    mjvScene scn;
    bool made = false;
    ~Scene();
  };

  void style(const mjData* d, const ObjectSpec& object, const SceneLook& look);
  void pattern(mjvGeom& g, SurfaceTexture t, double repeat_scale) const;
  void photo(mjvGeom& g, std::size_t slot, double repeat_scale) const;
  void apply_material(mjvGeom& g, int mat_id, double repeat_x, double repeat_y) const;
  unsigned photos_to_upload(const SurfacePhotos& photos);  // copies them into the process's memory
  void start_process();
  void add_clutter(const std::vector<ClutterSpec>& clutter);

  const HeadModel::Impl& model_;
  RenderSettings settings_;
  Scene scene_;
  mjvCamera cam_;
  mjvOption vopt_;
  std::vector<mjtByte> tex_rgb_;  // the model's texture pixels with the generated room patterns
  // The model as the GL side sees it: a shallow copy with the offscreen size, sampling and tex_rgb_.
  mjModel sized_;
  std::array<int, RenderProcess::kPhotoSlots> photo_textures_{};  // -1: the MJCF has no such slot
  // The photo in each photo_ slot's texture on the GL side; held, so that its address cannot be reused
  // by another photo while it stands for the uploaded pixels.
  std::array<std::shared_ptr<const Image>, RenderProcess::kPhotoSlots> uploaded_;
  std::unique_ptr<RenderProcess> process_;
};

}  // namespace anv1::head_detail
