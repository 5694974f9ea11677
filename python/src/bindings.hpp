#pragma once
// Pieces of one extension module that live in separate files (one binding per file).
#include <nanobind/nanobind.h>

namespace anv1::python {
/// anv1._flappy.FlappyGame and render(): one game stepped from Python (the gymnasium environment's engine).
void bind_flappy_game(nanobind::module_& m);
}  // namespace anv1::python
