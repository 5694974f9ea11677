// anv1.MlpShape, anv1.Mlp and anv1.RecurrentMlp: the network shapes, their batched forward passes and
// the stepping of nets with memory, on numpy.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/vector.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/recurrent.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace anv1::python {

namespace {

MlpShape make_shape(std::vector<int> sizes, const std::string& hidden, const std::string& output, bool recurrent,
                    int history) {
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
  KwargNames names = {{"MlpShape.sizes", "sizes"},
                      {"MlpShape", "sizes"},
                      {"MlpShape.memory.recurrent", "recurrent"},
                      {"MlpShape.memory.history", "history"}};
  for (std::size_t i = 0; i < sizes.size(); ++i)
    names["MlpShape.sizes[" + std::to_string(i) + "]"] = "sizes[" + std::to_string(i) + "]";
  return naming_kwargs(names, [&] { return MlpShape(std::move(sizes), h, o, MlpMemory{recurrent, history}); });
}

std::string shape_repr(const MlpShape& s) {
  std::string r = "MlpShape([";
  for (std::size_t i = 0; i < s.sizes.size(); ++i) r += (i ? ", " : "") + std::to_string(s.sizes[i]);
  r += "], hidden='" + std::string(activation_name(s.hidden)) + "', output='" + activation_name(s.output) + "'";
  if (s.memory.recurrent) r += ", recurrent=True";
  if (s.memory.history > 0) r += ", history=" + std::to_string(s.memory.history);
  return r + ")";
}

// A (lanes, n) float32 array argument, or (n,) for a one-lane net.
InArray<float> lanes_arg(const ArrayLike& x, const char* name, int lanes, int n, const char* what) {
  InArray<float> a = as_array<float>(x, name);
  const std::string want = "(" + std::to_string(lanes) + ", " + std::to_string(n) + ")" +
                           (lanes == 1 ? " or (" + std::to_string(n) + ",)" : "");
  if (a.ndim() == 1 && lanes == 1) {
    require_dim(a, 0, static_cast<std::size_t>(n), name, what);
    return a;
  }
  if (a.ndim() != 2)
    throw nb::value_error((std::string(name) + " must be " + want + ", got shape " + shape_text(a)).c_str());
  require_dim(a, 0, static_cast<std::size_t>(lanes), name, "rows (one per lane)");
  require_dim(a, 1, static_cast<std::size_t>(n), name, what);
  return a;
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
           [](MlpShape* self, std::vector<int> sizes, const std::string& hidden, const std::string& output,
              bool recurrent, int history) {
             new (self) MlpShape(make_shape(std::move(sizes), hidden, output, recurrent, history));
           },
           "sizes"_a, "hidden"_a = "sigmoid", "output"_a = "sigmoid", nb::kw_only(), "recurrent"_a = false,
           "history"_a = 0,
           "sizes: units per layer, input first (at least 2 layers of 1..65536 units).\n"
           "hidden, output: the activations, 'sigmoid', 'tanh', 'relu' or 'linear'.\n"
           "recurrent: an Elman net, the first hidden layer's last values fed back into it (needs a\n"
           "hidden layer). history: past inputs (0..16) the net sees besides the current one. A shape\n"
           "with either is stepped by RecurrentMlp; its first layer takes layer_inputs(0) inputs.\n"
           "Raises ValueError naming the argument for a bad size, activation or memory.")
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
      .def_prop_ro("recurrent", [](const MlpShape& s) { return s.memory.recurrent; },
                   "Whether the first hidden layer's last values feed back (an Elman net).")
      .def_prop_ro("history", [](const MlpShape& s) { return s.memory.history; },
                   "Past inputs the net sees besides the current one.")
      .def_prop_ro("state_size", &MlpShape::state_size,
                   "Values a net carries from one step to the next (0 for a feedforward net).")
      .def("layer_inputs", &MlpShape::layer_inputs, "layer"_a,
           "Inputs of W_layer: sizes[layer], and for layer 0 of a net with memory sizes[0] * (1 + history)\n"
           "+ (sizes[1] if recurrent), in the order x_t, x_{t-1}, ..., h_{t-1}.")
      .def("weight_offset", [](const MlpShape& s, int l) { return static_cast<long long>(s.weight_offset(l)); },
           "layer"_a, "Index of W_layer's first weight in a genome (layer = num_layers gives num_params).")
      .def("weight_count", [](const MlpShape& s, int l) { return static_cast<long long>(s.weight_count(l)); },
           "layer"_a, "Number of weights in W_layer, sizes[layer + 1] * layer_inputs(layer).")
      .def("bias_offset", [](const MlpShape& s, int l) { return static_cast<long long>(s.bias_offset(l)); },
           "layer"_a, "Index of b_layer's first bias in a genome.")
      .def("describe", &MlpShape::describe, "'3-50-1 sigmoid/sigmoid', as the CLI prints a network.")
      .def("__eq__", [](const MlpShape& a, const MlpShape& b) { return a == b; }, nb::is_operator())
      .def("__eq__", [](const MlpShape&, nb::handle) { return false; })
      .def("__hash__",
           [](const MlpShape& s) {
             return nb::hash(nb::make_tuple(nb::tuple(nb::cast(s.sizes)), static_cast<int>(s.hidden),
                                            static_cast<int>(s.output), s.memory.recurrent, s.memory.history));
           })
      .def("__repr__", &shape_repr)
      .def("__getstate__",
           [](const MlpShape& s) {
             return nb::make_tuple(s.sizes, std::string(activation_name(s.hidden)),
                                   std::string(activation_name(s.output)), s.memory.recurrent, s.memory.history);
           })
      .def("__setstate__",
           [](MlpShape& self, const nb::tuple& t) {
             // 3 items: a pickle from before nets had memory.
             if (t.size() != 3 && t.size() != 5) throw nb::value_error("MlpShape state must have 3 or 5 items");
             new (&self) MlpShape(make_shape(nb::cast<std::vector<int>>(t[0]), nb::cast<std::string>(t[1]),
                                             nb::cast<std::string>(t[2]), t.size() == 5 && nb::cast<bool>(t[3]),
                                             t.size() == 5 ? nb::cast<int>(t[4]) : 0));
           });

  nb::class_<Mlp>(m, "Mlp",
                  "Forward passes of one MlpShape without memory on numpy arrays, float32 throughout (a\n"
                  "shape with memory raises ValueError: RecurrentMlp steps it).\n\n"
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

  nb::class_<RecurrentMlp>(m, "RecurrentMlp",
                           "Steps nets with memory (MlpShape(..., recurrent=True) or history=k), one state per\n"
                           "lane: a lane is an individual, an environment of a vector env, an episode of a batch.\n"
                           "Rows are lanes. reset() starts an episode; each step() answers from the input and the\n"
                           "lane's own past. Feedforward shapes step too (their state is empty).\n\n"
                           "    net = anv1.RecurrentMlp(shape, lanes=N)\n"
                           "    net.reset()\n"
                           "    for t in range(T):\n"
                           "        actions = net.step(population, observations)   # (N, P), (N, in) -> (N, out)\n\n"
                           "One object is not for concurrent use from several threads (the state changes).")
      .def(nb::init<MlpShape, int>(), "shape"_a, "lanes"_a = 1,
           "lanes: independent states, 1..1048576, all reset. Raises ValueError for a bad count.")
      .def_prop_ro("shape", &RecurrentMlp::shape, "The network's MlpShape.")
      .def_prop_ro("lanes", &RecurrentMlp::lanes, "Independent states (rows of step's arrays).")
      .def_prop_ro(
          "state",
          [](const RecurrentMlp& net) {
            float* out = nullptr;
            const auto n = static_cast<std::size_t>(net.shape().state_size());
            Array2<float> a = new_array2<float>(static_cast<std::size_t>(net.lanes()), n, &out);
            // (state_size x lanes) column-major is (lanes, state_size) row-major.
            std::memcpy(out, net.state().data(), sizeof(float) * n * static_cast<std::size_t>(net.lanes()));
            return a;
          },
          nb::rv_policy::move, nb::sig("def state(self) -> numpy.typing.NDArray[numpy.float32]"),
          "A copy of every lane's state, (lanes, state_size): the last `history` inputs, newest first,\n"
          "then the fed-back hidden values.")
      .def(
          "reset",
          [](RecurrentMlp& net, std::optional<int> lane) {
            if (!lane) return net.reset();
            if (*lane < 0 || *lane >= net.lanes())
              throw nb::index_error(("lane " + std::to_string(*lane) + " not in 0.." + std::to_string(net.lanes() - 1)).c_str());
            net.reset(*lane);
          },
          "lane"_a = nb::none(), "Forgets every lane's past (an episode starts), or lane `lane`'s only.")
      .def(
          "step",
          [](RecurrentMlp& net, const ArrayLike& genomes_in, const ArrayLike& inputs_in) {
            const MlpShape& s = net.shape();
            InArray<float> g = as_array<float>(genomes_in, "genomes");
            const std::size_t params = static_cast<std::size_t>(s.num_params());
            // One genome (P,) for every lane, or one per lane (lanes, P).
            if (g.ndim() == 1) require_dim(g, 0, params, "genomes", "parameters of " + s.describe());
            else g = lanes_arg(genomes_in, "genomes", net.lanes(), s.num_params(), ("parameters of " + s.describe()).c_str());
            InArray<float> x = lanes_arg(inputs_in, "inputs", net.lanes(), s.inputs(), "inputs");
            const Eigen::Index cols = g.ndim() == 1 ? 1 : net.lanes();
            Eigen::Map<const Eigen::MatrixXf> gm(g.data(), s.num_params(), cols);
            Eigen::Map<const Eigen::MatrixXf> xm(x.data(), s.inputs(), net.lanes());
            const Eigen::MatrixXf y = net.step_batch(gm, xm);
            float* out = nullptr;
            nb::object result = x.ndim() == 1 ? nb::cast(new_array1<float>(static_cast<std::size_t>(s.outputs()), &out))
                                              : nb::cast(new_array2<float>(static_cast<std::size_t>(net.lanes()),
                                                                           static_cast<std::size_t>(s.outputs()), &out));
            std::memcpy(out, y.data(), sizeof(float) * static_cast<std::size_t>(y.size()));
            return result;
          },
          "genomes"_a, "inputs"_a,
          nb::sig("def step(self, genomes: numpy.typing.ArrayLike, inputs: numpy.typing.ArrayLike) -> "
                  "numpy.typing.NDArray[numpy.float32]"),
          "One step of every lane: genomes (lanes, P), or (P,) for all, and inputs (lanes, inputs) ->\n"
          "outputs (lanes, outputs) float32, row k from lane k's past; a one-lane net also takes inputs\n"
          "(inputs,) and gives (outputs,). Raises ValueError naming the argument for a wrong shape.")
      .def("__repr__", [](const RecurrentMlp& net) {
        return "RecurrentMlp(" + shape_repr(net.shape()) + ", lanes=" + std::to_string(net.lanes()) + ")";
      });
}

}  // namespace anv1::python
