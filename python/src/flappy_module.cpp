// anv1._flappy: Flappy Bird (anv1::flappy, anv1::tasks) for Python.
#include <nanobind/nanobind.h>

#include "bindings.hpp"

namespace nb = nanobind;

NB_MODULE(_flappy, m) {
  m.doc() = "Flappy Bird on Box2D: the population evaluation of a generation, and one game stepped from Python.";
  nb::module_::import_("anv1._evolve");  // MlpShape and the strategies' types, for signatures
  anv1::python::bind_flappy_game(m);
}
