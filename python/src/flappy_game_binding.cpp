// anv1._flappy.FlappyGame: one game stepped from Python, the engine of the gymnasium environment.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "anv1/env/flappy_game.hpp"
#include "anv1/env/flappy_render.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "image_array.hpp"

namespace nb = nanobind;

namespace anv1::python {
namespace {

// The game and a lock: step() and render() run without the GIL, so another Python thread may call
// into the same game meanwhile; the lock keeps it from reading a half-stepped world.
struct PyFlappyGame {
  PyFlappyGame(const FlappyConfig& cfg, int num_birds, std::uint64_t pipe_seed) : game(cfg, num_birds, pipe_seed) {}
  FlappyGame game;
  mutable std::mutex mutex;
};

using Lock = std::lock_guard<std::mutex>;
using Flaps = nb::ndarray<const std::uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using Observations = nb::ndarray<nb::numpy, float, nb::shape<-1, 3>, nb::c_contig>;
using Doubles = nb::ndarray<nb::numpy, double, nb::ndim<1>, nb::c_contig>;
using Ints = nb::ndarray<nb::numpy, std::int32_t, nb::ndim<1>, nb::c_contig>;
using Bools = nb::ndarray<nb::numpy, bool, nb::ndim<1>, nb::c_contig>;

// A numpy vector that owns a std::vector (no copy of its elements).
template <class Array, class T>
Array owned_vector(std::vector<T>&& v) {
  auto* owner = new std::vector<T>(std::move(v));
  nb::capsule free_owner(owner, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return Array(owner->data(), {owner->size()}, free_owner);
}

// One field per bird, gathered under the lock (bools as bytes: numpy bool is one byte, vector<bool> has no data()).
template <class Array, class T, class Get>
Array per_bird(const PyFlappyGame& g, Get get) {
  Lock lk(g.mutex);
  std::vector<T> out(static_cast<std::size_t>(g.game.num_birds()));
  for (int i = 0; i < g.game.num_birds(); ++i) out[static_cast<std::size_t>(i)] = get(g.game.bird(i));
  return owned_vector<Array>(std::move(out));
}

nb::typed<nb::dict, nb::str, nb::object> config_dict(const FlappyConfig& c) {
  nb::typed<nb::dict, nb::str, nb::object> d;
  d["screen_width"] = c.screen_width;
  d["screen_height"] = c.screen_height;
  d["ground_y"] = c.ground_y;
  d["ground_margin"] = c.ground_margin;
  d["ceiling_kills"] = c.ceiling_kills;
  d["bird_x"] = c.bird_x;
  d["bird_width"] = c.bird_width;
  d["bird_height"] = c.bird_height;
  d["bird_start_y"] = c.bird_start_y;
  d["bird_start_velocity"] = c.bird_start_velocity;
  d["flap_velocity"] = c.flap_velocity;
  d["gravity"] = c.gravity;
  d["max_fall_velocity"] = c.max_fall_velocity;
  d["pipe_width"] = c.pipe_width;
  d["pipe_length"] = c.pipe_length;
  d["pipe_gap"] = c.pipe_gap;
  d["gap_top_min"] = c.gap_top_min;
  d["gap_top_max"] = c.gap_top_max;
  d["scroll_speed"] = c.scroll_speed;
  d["first_pipe_x"] = c.first_pipe_x;
  d["second_pipe_x"] = c.second_pipe_x;
  d["spawn_x"] = c.spawn_x;
  d["spawn_trigger_x"] = c.spawn_trigger_x;
  d["max_frames"] = c.max_frames;
  d["fitness_per_frame"] = c.fitness_per_frame;
  d["fitness_per_pipe"] = c.fitness_per_pipe;
  d["obs_height_scale"] = c.obs_height_scale;
  d["obs_distance_scale"] = c.obs_distance_scale;
  d["first_pipe_read_early"] = c.first_pipe_read_early;
  d["hitbox_inset"] = c.hitbox_inset;
  return d;
}

}  // namespace

void bind_flappy_game(nb::module_& m) {
  nb::class_<FlappyBird>(m, "FlappyBirdState", "One bird's state after the frames played so far (a copy).")
      .def_ro("y", &FlappyBird::y, "Top edge, px (screen coordinates, down is positive).")
      .def_ro("velocity", &FlappyBird::velocity, "Vertical velocity, px/frame (negative = up).")
      .def_ro("alive", &FlappyBird::alive, "Whether the bird still flies.")
      .def_prop_ro("death", [](const FlappyBird& b) { return std::string(flappy_death_name(b.death)); },
                   "How it died: 'none', 'ground', 'pipe' or 'ceiling'.")
      .def_ro("death_frame", &FlappyBird::death_frame, "Frame in which it died, -1 while alive.")
      .def_ro("frames", &FlappyBird::frames, "Frames credited.")
      .def_ro("pipes", &FlappyBird::pipes, "Pipes passed.")
      .def_ro("fitness", &FlappyBird::fitness, "The paper's fitness: frames * 1 + pipes * 25 (the defaults).")
      .def("__repr__", [](const FlappyBird& b) {
        return "FlappyBirdState(alive=" + std::string(b.alive ? "True" : "False") + ", frames=" +
               std::to_string(b.frames) + ", pipes=" + std::to_string(b.pipes) + ", fitness=" +
               std::to_string(b.fitness) + ", death='" + flappy_death_name(b.death) + "')";
      });

  nb::class_<PyFlappyGame>(
      m, "FlappyGame",
      "One Flappy Bird game on Box2D: num_birds birds on the pipe sequence of pipe_seed, stepped one frame at a "
      "time. The rules and the 3 observations are the baseline's (Batchu 2017); see "
      "include/anv1/env/flappy_game.hpp.")
      .def(
          "__init__",
          [](PyFlappyGame* self, int num_birds, std::uint64_t pipe_seed, int max_frames) {
            FlappyConfig cfg;
            cfg.max_frames = max_frames;
            naming_kwargs({{"FlappyConfig.max_frames", "max_frames"}, {"FlappyGame.num_birds", "num_birds"}},
                          [&] { new (self) PyFlappyGame(cfg, num_birds, pipe_seed); });
          },
          nb::arg("num_birds") = 1, nb::arg("pipe_seed") = 0, nb::arg("max_frames") = FlappyConfig{}.max_frames,
          "Starts a game at frame 0. max_frames caps its length (the CLI's default, 10000).")
      .def_static("pipe_seed", &FlappyTask::pipe_seed, nb::arg("run_seed"), nb::arg("generation"),
                  "The pipe seed the CLI flies in generation `generation` of a run with seed `run_seed`.")
      .def_static(
          "pipe_gaps",
          [](std::uint64_t pipe_seed, int n) { return flappy_pipe_gaps(FlappyConfig{}, pipe_seed, n); },
          nb::arg("pipe_seed"), nb::arg("n"), "The first n gap tops (px) of the pipe sequence of pipe_seed.")
      .def_prop_ro("config", [](const PyFlappyGame& g) { return config_dict(g.game.config()); },
                   "Every constant of the game (px, frames), as FlappyConfig names them.")
      .def_prop_ro("num_birds", [](const PyFlappyGame& g) { return g.game.num_birds(); }, "Birds in the game.")
      .def_prop_ro("frame", [](const PyFlappyGame& g) { Lock lk(g.mutex); return g.game.frame(); },
                   "Frames played so far.")
      .def_prop_ro("alive", [](const PyFlappyGame& g) { Lock lk(g.mutex); return g.game.alive(); },
                   "Birds still alive.")
      .def_prop_ro("done", [](const PyFlappyGame& g) { Lock lk(g.mutex); return g.game.done(); },
                   "True once every bird is dead or max_frames frames have been played.")
      .def_prop_ro("score", [](const PyFlappyGame& g) { Lock lk(g.mutex); return g.game.score(); },
                   "Pipes passed by the birds (the on-screen score).")
      .def_prop_ro("gap_history", [](const PyFlappyGame& g) { Lock lk(g.mutex); return g.game.gap_history(); },
                   "Gap tops (px) of every pipe created so far.")
      .def(
          "observe",
          [](const PyFlappyGame& g) {
            Lock lk(g.mutex);
            const int n = g.game.num_birds();
            std::vector<float> out(static_cast<std::size_t>(n) * 3);
            for (int i = 0; i < n; ++i) g.game.observe(i, out.data() + 3 * i);
            auto* owner = new std::vector<float>(std::move(out));
            nb::capsule free_owner(owner, [](void* p) noexcept { delete static_cast<std::vector<float>*>(p); });
            return Observations(owner->data(), {static_cast<std::size_t>(n), 3}, free_owner);
          },
          "The baseline's 3 inputs of every bird, (num_birds, 3) float32: y / 512 - 0.5, the next pipe's x / 450 "
          "- 0.5, its gap centre / 512 - 0.5.")
      .def(
          "step",
          [](PyFlappyGame& g, Flaps flap) {
            if (flap.shape(0) != static_cast<std::size_t>(g.game.num_birds()))
              throw nb::value_error(("flap must hold one entry per bird (num_birds = " +
                                     std::to_string(g.game.num_birds()) + "), got " + std::to_string(flap.shape(0)))
                                        .c_str());
            std::vector<std::uint8_t> flaps(flap.data(), flap.data() + flap.shape(0));
            nb::gil_scoped_release no_gil;
            Lock lk(g.mutex);
            if (g.game.done()) throw std::logic_error("FlappyGame.step: the game is over (done is True)");
            g.game.step(flaps);
          },
          nb::arg("flap"),
          "Plays one frame: bird i flaps where flap[i] != 0 (one entry per bird; a 1-d numpy array of any "
          "integer or bool dtype, converted to uint8). Dead birds ignore theirs. RuntimeError once done.")
      .def(
          "bird", [](const PyFlappyGame& g, int i) { Lock lk(g.mutex); return g.game.bird(i); }, nb::arg("i"),
          "A copy of bird i's state (IndexError outside 0..num_birds-1).")
      .def("fitness", [](const PyFlappyGame& g) { return per_bird<Doubles, double>(g, [](const FlappyBird& b) { return b.fitness; }); },
           "Every bird's fitness, (num_birds,) float64.")
      .def("pipes", [](const PyFlappyGame& g) { return per_bird<Ints, std::int32_t>(g, [](const FlappyBird& b) { return b.pipes; }); },
           "Pipes each bird passed, (num_birds,) int32.")
      .def("alive_mask", [](const PyFlappyGame& g) { return per_bird<Bools, std::uint8_t>(g, [](const FlappyBird& b) -> std::uint8_t { return b.alive; }); },
           "Which birds still fly, (num_birds,) bool.")
      .def(
          "render",
          [](const PyFlappyGame& g, int scale, int generation, const std::string& label) {
            FlappyOverlay overlay;
            overlay.generation = generation;
            overlay.label = label;
            Image frame;
            {
              nb::gil_scoped_release no_gil;
              Lock lk(g.mutex);
              frame = render_flappy(g.game, overlay, scale);
            }
            return to_numpy(std::move(frame));
          },
          nb::arg("scale") = 1, nb::arg("generation") = -1, nb::arg("label") = "",
          "The game drawn as an RGB frame, (512 * scale, 288 * scale, 3) uint8; scale in 1..8. generation >= 0 "
          "and label are written over it.");
}

}  // namespace anv1::python
