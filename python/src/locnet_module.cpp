// anv1._locnet: LocNet (anv1::locnet, OpenCV DNN) for Python.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "anv1/core/cell.hpp"
#include "anv1/locnet/locnet.hpp"
#include "errors.hpp"
#include "image_input.hpp"

namespace nb = nanobind;
using anv1::locnet::LocNet;
using anv1::locnet::Prediction;

namespace {

// A LocNet is not safe to call from two threads at once and classify() runs without the GIL: the
// lock serialises callers of one instance (give each thread its own LocNet to run in parallel).
struct PyLocNet {
  explicit PyLocNet(const anv1::locnet::LocNetConfig& cfg) : net(cfg) {}
  LocNet net;
  std::mutex mutex;
};

using Probs = nb::ndarray<nb::numpy, float, nb::shape<anv1::kNumCells>, nb::c_contig>;
using BatchProbs = nb::ndarray<nb::numpy, float, nb::shape<-1, anv1::kNumCells>, nb::c_contig>;
using Cells = nb::ndarray<nb::numpy, std::int64_t, nb::ndim<1>, nb::c_contig>;

// The model shipped in the package: anv1/models/locnet.json next to this module.
std::filesystem::path shipped_card() {
  auto file = nb::cast<std::string>(nb::module_::import_("anv1._locnet").attr("__file__"));
  return std::filesystem::path(file).parent_path() / "models" / "locnet.json";
}

template <class T>
T* owned_copy(std::vector<T>&& v, nb::capsule& owner_out) {
  auto* owner = new std::vector<T>(std::move(v));
  owner_out = nb::capsule(owner, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return owner->data();
}

}  // namespace

NB_MODULE(_locnet, m) {
  m.doc() = "LocNet: where the object is in a camera image (3x3 grid + none).";
  m.attr("CELL_NAMES") = nb::make_tuple("top-left", "top-center", "top-right", "left", "center", "right",
                                        "bottom-left", "bottom-center", "bottom-right", "none");
  static_assert(anv1::kNumCells == 10, "CELL_NAMES lists the 10 classes of anv1/core/cell.hpp");

  nb::class_<Prediction>(m, "Prediction", "One classification: LocNet's probabilities and their argmax.")
      .def_prop_ro(
          "probs",
          [](const Prediction& p) {
            nb::capsule owner;
            float* d = owned_copy(std::vector<float>(p.probs.begin(), p.probs.end()), owner);
            return Probs(d, {static_cast<std::size_t>(anv1::kNumCells)}, owner);
          },
          nb::rv_policy::move,  // a fresh array that owns its copy, not a view into the Prediction
          "Softmax probabilities in cell order (CELL_NAMES), (10,) float32, summing to 1.")
      .def_prop_ro("cell", [](const Prediction& p) { return anv1::cell_name(static_cast<int>(p.cell)); },
                   "The most probable cell's name ('top-left' .. 'bottom-right', 'none').")
      .def_prop_ro("cell_index", [](const Prediction& p) { return static_cast<int>(p.cell); },
                   "The most probable cell's index, 0 (top-left) .. 8 (bottom-right), 9 (none).")
      .def_ro("confidence", &Prediction::confidence, "probs[cell_index].")
      .def("__repr__", [](const Prediction& p) {
        return "Prediction(cell='" + anv1::cell_name(static_cast<int>(p.cell)) +
               "', confidence=" + std::to_string(p.confidence) + ")";
      });

  nb::class_<PyLocNet>(m, "LocNet",
                       "The CNN that says in which cell of the 3x3 grid (or nowhere) an object lies, run on OpenCV's "
                       "DNN module. Not for two threads at once: calls on one instance are serialised.")
      .def(
          "__init__",
          [](PyLocNet* self, std::optional<std::filesystem::path> card, int threads, bool verify_sha256) {
            anv1::locnet::LocNetConfig cfg;
            cfg.card = card ? *card : shipped_card();
            cfg.threads = threads;
            cfg.verify_sha256 = verify_sha256;
            if (!std::filesystem::exists(cfg.card)) {
              PyErr_SetString(PyExc_FileNotFoundError, ("card: no model card at " + cfg.card.string()).c_str());
              throw nb::python_error();
            }
            anv1::python::naming_kwargs({{"LocNetConfig.threads", "threads"}, {"LocNetConfig.card", "card"}},
                                        [&] { new (self) PyLocNet(cfg); });
          },
          nb::arg("card") = nb::none(), nb::arg("threads") = 1, nb::arg("verify_sha256") = true,
          "Loads the model card `card` (a models/locnet.json; default: the model shipped in the package) and "
          "its .onnx, verifying its sha256. threads > 0 sets OpenCV's process-wide thread count (0 leaves it). "
          "FileNotFoundError for a missing card, RuntimeError for an unusable model.")
      .def(
          "classify",
          [](PyLocNet& self, nb::handle image) {
            anv1::Image img = anv1::python::rgb_image(image, "image");
            nb::gil_scoped_release no_gil;
            std::lock_guard<std::mutex> lk(self.mutex);
            return self.net.classify(img);
          },
          nb::arg("image"),
          nb::sig("def classify(self, image: numpy.typing.NDArray[numpy.uint8]) -> Prediction"),
          "Classifies one RGB image, (height, width, 3) uint8 (another size is resized to the net's input with "
          "area averaging). TypeError for a non-array or another dtype, ValueError for another shape.")
      .def(
          "classify_batch",
          [](PyLocNet& self, nb::handle images) {
            std::vector<anv1::Image> imgs = anv1::python::rgb_images(images, "images");
            std::vector<Prediction> preds;
            {
              nb::gil_scoped_release no_gil;
              std::lock_guard<std::mutex> lk(self.mutex);
              preds = self.net.classify(imgs);
            }
            std::vector<float> probs;
            std::vector<std::int64_t> cells;
            for (const auto& p : preds) {
              probs.insert(probs.end(), p.probs.begin(), p.probs.end());
              cells.push_back(static_cast<std::int64_t>(p.cell));
            }
            const std::size_t n = preds.size();
            nb::capsule probs_owner, cells_owner;
            float* pd = owned_copy(std::move(probs), probs_owner);
            std::int64_t* cd = owned_copy(std::move(cells), cells_owner);
            return std::make_pair(BatchProbs(pd, {n, static_cast<std::size_t>(anv1::kNumCells)}, probs_owner),
                                  Cells(cd, {n}, cells_owner));
          },
          nb::arg("images"),
          nb::sig("def classify_batch(self, images: numpy.typing.NDArray[numpy.uint8]) -> "
                  "tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.int64]]"),
          "Classifies a batch in one forward pass: images (batch, height, width, 3) uint8 -> (probs (batch, 10) "
          "float32, cell indices (batch,) int64). Errors as classify.")
      .def_prop_ro(
          "input_size",
          [](PyLocNet& self) { return std::make_pair(self.net.card().width, self.net.card().height); },
          "(width, height) of the network's input, pixels.")
      .def_prop_ro("card_path", [](PyLocNet& self) { return self.net.config().card; }, "The model card loaded.")
      .def_prop_ro("val_accuracy", [](PyLocNet& self) { return self.net.card().val_accuracy; },
                   "Validation accuracy the training script recorded in the card.")
      .def_prop_ro("test_accuracy", [](PyLocNet& self) { return self.net.card().test_accuracy; },
                   "Accuracy on the card's fresh-seed test set, -1 when none was recorded.");
}
