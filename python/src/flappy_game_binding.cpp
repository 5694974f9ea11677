// anv1._flappy.FlappyGame: one game stepped from Python.
#include "bindings.hpp"

namespace anv1::python {
void bind_flappy_game(nanobind::module_&) {}
}  // namespace anv1::python
