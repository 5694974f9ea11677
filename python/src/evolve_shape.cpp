// anv1.MlpShape and anv1.Mlp: the network shapes and their batched forward passes on numpy.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <cstring>
#include <string>
#include <vector>

#include "anv1/evolve/mlp.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace anv1::python {

namespace {

MlpShape make_shape(std::vector<int> sizes, const std::string& hidden, const std::string& output) {
  Activation h, o;
  try {
    h = parse_activation(hidden);
  } catch (const std::invalid_argument&) {
    throw nb::value_error(("hidden must be 'sigmoid', 'tanh', 'relu' or 'linear', got '" + hidden + "'").c_str());
  }
  try {
    o = parse_activation(output);
  } catch (const std::invalid_argument&) {
    throw nb::value_error(("output must be 'sigmoid', 'tanh', 'relu' or 'linear', got '" + output + "'").c_str());
  }
  // The library names MlpShape.sizes[i]; the argument is `sizes`.
  KwargNames names = {{"MlpShape.sizes", "sizes"}, {"MlpShape", "sizes"}};
  for (std::size_t i = 0; i < sizes.size(); ++i)
    names["MlpShape.sizes[" + std::to_string(i) + "]"] = "sizes[" + std::to_string(i) + "]";
  return naming_kwargs(names, [&] { return MlpShape(std::move(sizes), h, o); });
}

std::string shape_repr(const MlpShape& s) {
  std::string r = "MlpShape([";
  for (std::size_t i = 0; i < s.sizes.size(); ++i) r += (i ? ", " : "") + std::to_string(s.sizes[i]);
  return r + "], hidden='" + activation_name(s.hidden) + "', output='" + activation_name(s.output) + "')";
}

// A genome argument: 1-D of shape.num_params() floats.
InArray<float> genome_arg(const MlpShape& s, const ArrayLike& x, const char* name) {
  InArray<float> g = as_array<float>(x, name);
  require_ndim(g, 1, name, "(P,)");
  require_dim(g, 0, static_cast<std::size_t>(s.num_params()), name, "parameters of " + s.describe());
  return g;
}

}  // namespace

void bind_shape(nb::module_& m) {
  nb::class_<MlpShape>(m, "MlpShape",
                       "Layer sizes and activations of a fixed-topology MLP, e.g. MlpShape([3, 50, 1]).\n\n"
                       "A genome is a flat float32 vector of num_params values, layer by layer: W_0 (sizes[1] x\n"
                       "sizes[0], column-major: the weights leaving input j are contiguous), b_0, W_1, b_1, ...\n"
                       "weight_offset(l) and bias_offset(l) locate each layer.")
      .def("__init__",
           [](MlpShape* self, std::vector<int> sizes, const std::string& hidden, const std::string& output) {
             new (self) MlpShape(make_shape(std::move(sizes), hidden, output));
           },
           "sizes"_a, "hidden"_a = "sigmoid", "output"_a = "sigmoid",
           "sizes: units per layer, input first (at least 2 layers of 1..65536 units).\n"
           "hidden, output: the activations, 'sigmoid', 'tanh', 'relu' or 'linear'.\n"
           "Raises ValueError naming the argument for a bad size or activation.")
      .def_prop_ro("sizes", [](const MlpShape& s) { return s.sizes; }, "Units per layer, input first.")
      .def_prop_ro("hidden", [](const MlpShape& s) { return std::string(activation_name(s.hidden)); },
                   "Activation of every hidden layer.")
      .def_prop_ro("output", [](const MlpShape& s) { return std::string(activation_name(s.output)); },
                   "Activation of the output layer.")
      .def_prop_ro("num_params", [](const MlpShape& s) { return static_cast<long long>(s.num_params()); },
                   "Parameters (weights and biases) of one genome, P.")
      .def_prop_ro("num_layers", &MlpShape::num_layers, "Weight layers (len(sizes) - 1).")
      .def_prop_ro("inputs", &MlpShape::inputs, "Input units.")
      .def_prop_ro("outputs", &MlpShape::outputs, "Output units.")
      .def("weight_offset", [](const MlpShape& s, int l) { return static_cast<long long>(s.weight_offset(l)); },
           "layer"_a, "Index of W_layer's first weight in a genome (layer = num_layers gives num_params).")
      .def("weight_count", [](const MlpShape& s, int l) { return static_cast<long long>(s.weight_count(l)); },
           "layer"_a, "Number of weights in W_layer, sizes[layer + 1] * sizes[layer].")
      .def("bias_offset", [](const MlpShape& s, int l) { return static_cast<long long>(s.bias_offset(l)); },
           "layer"_a, "Index of b_layer's first bias in a genome.")
      .def("describe", &MlpShape::describe, "'3-50-1 sigmoid/sigmoid', as the CLI prints a network.")
      .def("__eq__", [](const MlpShape& a, const MlpShape& b) { return a == b; }, nb::is_operator())
      .def("__eq__", [](const MlpShape&, nb::handle) { return false; })
      .def("__hash__",
           [](const MlpShape& s) {
             return nb::hash(nb::make_tuple(nb::tuple(nb::cast(s.sizes)), static_cast<int>(s.hidden),
                                            static_cast<int>(s.output)));
           })
      .def("__repr__", &shape_repr)
      .def("__getstate__",
           [](const MlpShape& s) {
             return nb::make_tuple(s.sizes, std::string(activation_name(s.hidden)),
                                   std::string(activation_name(s.output)));
           })
      .def("__setstate__", [](MlpShape& self, const std::tuple<std::vector<int>, std::string, std::string>& t) {
        new (&self) MlpShape(make_shape(std::get<0>(t), std::get<1>(t), std::get<2>(t)));
      });

  nb::class_<Mlp>(m, "Mlp",
                  "Forward passes of one MlpShape on numpy arrays, float32 throughout.\n\n"
                  "Inputs are anything numpy.asarray takes; float32 C-contiguous arrays are read in place.\n"
                  "Outputs are fresh arrays. The GIL is released while computing.")
      .def(nb::init<MlpShape>(), "shape"_a)
      .def_prop_ro("shape", &Mlp::shape, "The network's MlpShape.")
      .def(
          "forward",
          [](const Mlp& net, const ArrayLike& genome_in, const ArrayLike& inputs_in) {
            const MlpShape& s = net.shape();
            InArray<float> g = genome_arg(s, genome_in, "genome");
            InArray<float> x = as_array<float>(inputs_in, "inputs");
            if (x.ndim() != 1 && x.ndim() != 2)
              throw nb::value_error(("inputs must be (B, " + std::to_string(s.inputs()) + ") or (" +
                                     std::to_string(s.inputs()) + ",), got shape " + shape_text(x))
                                        .c_str());
            require_dim(x, x.ndim() - 1, static_cast<std::size_t>(s.inputs()), "inputs", "inputs");
            const std::size_t batch = x.ndim() == 2 ? x.shape(0) : 1;
            float* out = nullptr;
            nb::object result = x.ndim() == 2 ? nb::cast(new_array2<float>(batch, s.outputs(), &out))
                                              : nb::cast(new_array1<float>(s.outputs(), &out));
            {
              nb::gil_scoped_release release;
              // (B, in) row-major is (in x B) column-major: each input row is one column, read in place.
              Eigen::Map<const Eigen::MatrixXf> xm(x.data(), s.inputs(), static_cast<Eigen::Index>(batch));
              Eigen::Map<const Eigen::VectorXf> gm(g.data(), s.num_params());
              Eigen::MatrixXf y = net.forward_batch(gm, xm);
              std::memcpy(out, y.data(), sizeof(float) * static_cast<std::size_t>(y.size()));
            }
            return result;
          },
          "genome"_a, "inputs"_a,
          nb::sig("def forward(self, genome: numpy.typing.ArrayLike, inputs: numpy.typing.ArrayLike) -> "
                  "numpy.typing.NDArray[numpy.float32]"),
          "One genome (P,) on a batch of inputs (B, inputs) -> outputs (B, outputs) float32; a single input\n"
          "(inputs,) gives (outputs,). Raises ValueError naming the argument for a wrong shape, TypeError\n"
          "for a non-numeric array.")
      .def(
          "forward_population",
          [](const Mlp& net, const ArrayLike& genomes_in, const ArrayLike& inputs_in) {
            const MlpShape& s = net.shape();
            InArray<float> g = as_array<float>(genomes_in, "genomes");
            require_ndim(g, 2, "genomes", "(N, P)");
            require_dim(g, 1, static_cast<std::size_t>(s.num_params()), "genomes", "parameters of " + s.describe());
            InArray<float> x = as_array<float>(inputs_in, "inputs");
            require_ndim(x, 2, "inputs", "(N, inputs)");
            require_dim(x, 0, g.shape(0), "inputs", "rows (one per genome)");
            require_dim(x, 1, static_cast<std::size_t>(s.inputs()), "inputs", "inputs");
            const std::size_t n = g.shape(0);
            float* out = nullptr;
            Array2<float> result = new_array2<float>(n, s.outputs(), &out);
            {
              nb::gil_scoped_release release;
              Mlp local(s);  // forward_unchecked uses scratch buffers: one Mlp per call keeps calls thread-safe
              for (std::size_t i = 0; i < n; ++i)
                local.forward_unchecked(g.data() + i * s.num_params(), x.data() + i * s.inputs(),
                                        out + i * s.outputs());
            }
            return result;
          },
          "genomes"_a, "inputs"_a,
          nb::sig("def forward_population(self, genomes: numpy.typing.ArrayLike, inputs: numpy.typing.ArrayLike) -> "
                  "numpy.typing.NDArray[numpy.float32]"),
          "Each genome on its own input: genomes (N, P) and inputs (N, inputs) -> outputs (N, outputs)\n"
          "float32, row i = genome i on input i (a population acting in N environments).")
      .def("__repr__", [](const Mlp& net) { return "Mlp(" + shape_repr(net.shape()) + ")"; });
}

}  // namespace anv1::python
