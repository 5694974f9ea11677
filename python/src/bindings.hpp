#pragma once
// Pieces of one extension module that live in separate files (one binding per file).
#include <nanobind/nanobind.h>

namespace anv1::python {
/// anv1._flappy.FlappyGame and render(): one game stepped from Python (the gymnasium environment's engine).
void bind_flappy_game(nanobind::module_& m);

/// anv1._evolve: MlpShape and Mlp (evolve_shape.cpp).
void bind_shape(nanobind::module_& m);
/// anv1._evolve: Rng and the genetic operators (evolve_operators.cpp).
void bind_operators(nanobind::module_& m);
/// anv1._evolve: Winner, Anv1Strategy, BatchuStrategy (evolve_strategies.cpp).
void bind_strategies(nanobind::module_& m);
}  // namespace anv1::python
