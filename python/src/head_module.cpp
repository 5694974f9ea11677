// anv1._head: the simulated NAO head (anv1::head, MuJoCo) for Python; anv1.head imports it on first use
// only, so that `import anv1` loads no MuJoCo.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>

#include <cstdint>
#include <mutex>
#include <string>

#include "anv1/core/cell.hpp"
#include "anv1/core/head_robot.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/tasks/center_task.hpp"
#include "errors.hpp"
#include "image_array.hpp"

namespace nb = nanobind;

namespace {

// The world and a lock: apply() and render() run without the GIL, and a HeadWorld is for one thread at
// a time, so the lock serialises Python threads that share one.
struct PyHeadWorld {
  explicit PyHeadWorld(anv1::HeadWorldConfig cfg) : world(std::move(cfg)) {}
  anv1::HeadWorld world;
  std::mutex mutex;
};
using Lock = std::lock_guard<std::mutex>;

anv1::HeadCommand command_from(int command, const char* name) {
  if (command < 0 || command >= anv1::head_command_count(1))  // the Python API is 1-DOF
    throw nb::value_error((std::string(name) + " must be 0 (move-left), 1 (no-movement) or 2 (move-right), got " +
                           std::to_string(command))
                              .c_str());
  return static_cast<anv1::HeadCommand>(command);
}

anv1::Cell cell_from(int cell, const char* name) {
  if (cell < 0 || cell >= anv1::kNumCells)
    throw nb::value_error((std::string(name) + " must be a cell index in 0..9, got " + std::to_string(cell)).c_str());
  return static_cast<anv1::Cell>(cell);
}

}  // namespace

NB_MODULE(_head, m) {
  m.doc() = "The MuJoCo NAO head world with its camera (imported on first use: it loads MuJoCo).";
  m.attr("COMMAND_NAMES") = nb::make_tuple("move-left", "no-movement", "move-right");
  m.attr("START_SIDES") = nb::make_tuple("left", "center", "right");

  nb::class_<anv1::GroundTruth>(m, "GroundTruth", "Where the object really is (what only a simulator knows).")
      .def_prop_ro("cell", [](const anv1::GroundTruth& t) { return anv1::cell_name(static_cast<int>(t.cell)); },
                   "Cell of the object's projected centre ('top-left' .. 'bottom-right'), 'none' when out of view.")
      .def_prop_ro("cell_index", [](const anv1::GroundTruth& t) { return static_cast<int>(t.cell); },
                   "That cell's index, 0..8 row-major, 9 for none.")
      .def_ro("u", &anv1::GroundTruth::u, "Projected centre, normalised image x (0 left .. 1 right).")
      .def_ro("v", &anv1::GroundTruth::v, "Projected centre, normalised image y (0 top .. 1 bottom).")
      .def_ro("bearing", &anv1::GroundTruth::bearing, "Object's azimuth from the camera axis, rad (positive = left).")
      .def("__repr__", [](const anv1::GroundTruth& t) {
        return "GroundTruth(cell='" + anv1::cell_name(static_cast<int>(t.cell)) + "', u=" + std::to_string(t.u) +
               ", v=" + std::to_string(t.v) + ")";
      });

  m.def(
      "reward_center",
      [](int cell, int action) { return anv1::reward_center(cell_from(cell, "cell"), command_from(action, "action")); },
      nb::arg("cell"), nb::arg("action"),
      "The paper's reward (anv1::reward_center): 100 for the action that moves the object toward the centre "
      "column (left column -> 0 move-left, centre -> 1 no-movement, right -> 2 move-right), else 0; 0 for 'none'.");

  nb::class_<PyHeadWorld>(m, "HeadWorld",
                          "The simulated NAO head (HeadYaw + HeadPitch) with its top camera, a table and one object, "
                          "rendered headless by OSMesa in a render process of its own. Construction ~0.3 s (the process "
                          "starts); render ~0.3 ms at 64x64.")
      .def(
          "__init__",
          [](PyHeadWorld* self, int width, int height, double fovy_deg, bool shadows, bool antialias,
             double yaw_increment, double start_jitter, double start_depth_min, double start_depth_max,
             double move_speed_fraction) {
            anv1::HeadWorldConfig cfg;
            cfg.width = width;
            cfg.height = height;
            cfg.fovy_deg = fovy_deg;
            cfg.shadows = shadows;
            cfg.antialias = antialias;
            cfg.yaw_increment = yaw_increment;
            cfg.start_jitter = start_jitter;
            cfg.start_depth_min = start_depth_min;
            cfg.start_depth_max = start_depth_max;
            cfg.move_speed_fraction = move_speed_fraction;
            anv1::python::KwargNames names;
            for (const char* f : {"width", "height", "fovy_deg", "yaw_increment", "start_jitter", "start_depth_min",
                                  "start_depth_max", "move_speed_fraction"})
              names[std::string("HeadWorldConfig.") + f] = f;
            nb::gil_scoped_release no_gil;  // ~70 ms of MJCF compile and GL set-up
            anv1::python::naming_kwargs(names, [&] { new (self) PyHeadWorld(cfg); });
          },
          nb::kw_only(), nb::arg("width") = 64, nb::arg("height") = 64,
          nb::arg("fovy_deg") = anv1::HeadWorldConfig{}.fovy_deg, nb::arg("shadows") = false,
          nb::arg("antialias") = false, nb::arg("yaw_increment") = anv1::HeadWorldConfig{}.yaw_increment,
          nb::arg("start_jitter") = anv1::HeadWorldConfig{}.start_jitter,
          nb::arg("start_depth_min") = anv1::HeadWorldConfig{}.start_depth_min,
          nb::arg("start_depth_max") = anv1::HeadWorldConfig{}.start_depth_max,
          nb::arg("move_speed_fraction") = anv1::HeadWorldConfig{}.move_speed_fraction,
          "Loads the built-in scene and makes a GL context. Image width x height pixels (8..1024); "
          "yaw_increment rad per move (default 10 deg). ValueError naming the keyword for a value out of range.")
      .def(
          "reset",
          [](PyHeadWorld& w, const std::string& start, std::uint64_t seed) {
            const anv1::StartSide side = anv1::parse_start_side(start);
            // The Python API is 1-DOF (three actions): only the middle row can be centred.
            if (!anv1::is_middle_row(side))
              throw nb::value_error(("start must be left, center or right, got '" + start + "'").c_str());
            nb::gil_scoped_release no_gil;
            Lock lk(w.mutex);
            w.world.reset(side, seed);
          },
          nb::arg("start"), nb::arg("seed"),
          "Head to the start pose at rest; the object to the 'left', 'center' or 'right' column of the middle row, "
          "its look, depth and jitter drawn from seed (the same seed gives the same scene).")
      .def(
          "render",
          [](PyHeadWorld& w) {
            anv1::Image frame;
            {
              nb::gil_scoped_release no_gil;
              Lock lk(w.mutex);
              frame = w.world.render();
            }
            return anv1::python::to_numpy(std::move(frame));
          },
          "The camera's RGB frame, (height, width, 3) uint8.")
      .def(
          "apply",
          [](PyHeadWorld& w, int command) {
            const anv1::HeadCommand c = command_from(command, "command");
            nb::gil_scoped_release no_gil;
            Lock lk(w.mutex);
            w.world.apply(c);
          },
          nb::arg("command"),
          "Moves the head by one command: 0 move-left (yaw + yaw_increment), 1 no-movement, 2 move-right, clamped to "
          "the joint range, and simulates until it settles.")
      .def(
          "ground_truth",
          [](PyHeadWorld& w) {
            Lock lk(w.mutex);
            return *w.world.ground_truth();  // a HeadWorld always knows where its object is
          },
          "Where the object is in the current view.")
      .def_prop_ro("yaw", [](PyHeadWorld& w) { Lock lk(w.mutex); return w.world.yaw(); }, "HeadYaw, rad (positive = left).")
      .def_prop_ro("yaw_limits", [](PyHeadWorld& w) { Lock lk(w.mutex); return w.world.yaw_limits(); },
                   "(yaw_min, yaw_max), rad.")
      .def_prop_ro("width", [](PyHeadWorld& w) { return w.world.config().width; }, "Image width, pixels.")
      .def_prop_ro("height", [](PyHeadWorld& w) { return w.world.config().height; }, "Image height, pixels.")
      .def_prop_ro("sim_time", [](PyHeadWorld& w) { Lock lk(w.mutex); return w.world.sim_time(); },
                   "Simulated seconds since construction.");
}
