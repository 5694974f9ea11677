// anv1._evolve: the evolution core (anv1::evolve) for Python.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "anv1/evolve/mlp.hpp"

namespace nb = nanobind;

NB_MODULE(_evolve, m) {
  m.doc() = "The ANv1 evolution core: MLP shapes, batched forward passes, strategies and operators.";
  m.attr("__version__") = ANV1_VERSION_STRING;
  nb::class_<anv1::MlpShape>(m, "MlpShape", "Layer sizes and activations of a fixed-topology MLP.")
      .def("__init__", [](anv1::MlpShape* self, std::vector<int> sizes) { new (self) anv1::MlpShape(std::move(sizes)); },
           nb::arg("sizes"))
      .def_prop_ro("num_params", [](const anv1::MlpShape& s) { return static_cast<long long>(s.num_params()); });
}
