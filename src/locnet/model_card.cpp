// The model card (models/locnet.json): bounded, parsed and checked field by field, each failure a
// ModelCardError naming the file and the field. No OpenCV: the card is plain JSON.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>

#include "anv1/core/files.hpp"
#include "anv1/core/json_text.hpp"
#include "anv1/locnet/locnet.hpp"

namespace anv1::locnet {
namespace {

using nlohmann::json;

// A model card is a few hundred bytes of JSON.
constexpr std::uint64_t kMaxCardBytes = 1ULL << 20;

[[noreturn]] void card_fail(const std::filesystem::path& path, const std::string& what) {
  throw ModelCardError("model card '" + path.string() + "': " + what);
}

const json& field(const json& j, const char* key, const std::filesystem::path& path, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end()) card_fail(path, "missing field '" + where + key + "'");
  return *it;
}

std::string get_string(const json& j, const char* key, const std::filesystem::path& path, const std::string& where) {
  const json& v = field(j, key, path, where);
  if (!v.is_string()) card_fail(path, "field '" + where + key + "' must be a string");
  return v.get<std::string>();
}

double get_number(const json& j, const char* key, const std::filesystem::path& path, const std::string& where) {
  const json& v = field(j, key, path, where);
  if (!v.is_number()) card_fail(path, "field '" + where + key + "' must be a number");
  return v.get<double>();
}

std::array<float, 3> get_triple(const json& j, const char* key, const std::filesystem::path& path) {
  const json& v = field(j, key, path, "input.");
  if (!v.is_array() || v.size() != 3 || !std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); }))
    card_fail(path, std::string("field 'input.") + key + "' must be an array of 3 numbers");
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
}

}  // namespace

ModelCard parse_card(const std::string& text, const std::filesystem::path& card_path) {
  if (const std::string too_deep = json_depth_problem(text); !too_deep.empty()) card_fail(card_path, too_deep);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    card_fail(card_path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) card_fail(card_path, "not a JSON object");
  ModelCard c;
  std::string model = get_string(j, "model", card_path, "");
  if (model.empty()) card_fail(card_path, "field 'model' is empty");
  c.model_path = std::filesystem::path(model).is_absolute() ? std::filesystem::path(model)
                                                             : card_path.parent_path() / model;
  c.sha256 = get_string(j, "sha256", card_path, "");
  if (c.sha256.size() != 64 ||
      !std::all_of(c.sha256.begin(), c.sha256.end(), [](char ch) { return std::isxdigit(static_cast<unsigned char>(ch)); }))
    card_fail(card_path, "field 'sha256' must be 64 hex digits");
  std::transform(c.sha256.begin(), c.sha256.end(), c.sha256.begin(), [](char ch) { return static_cast<char>(std::tolower(ch)); });

  const json& classes = field(j, "classes", card_path, "");
  if (!classes.is_array() || classes.size() != static_cast<std::size_t>(kNumCells))
    card_fail(card_path, "field 'classes' must list " + std::to_string(kNumCells) + " names");
  for (int i = 0; i < kNumCells; ++i) {
    const json& n = classes[static_cast<std::size_t>(i)];
    if (!n.is_string() || n.get<std::string>() != kCellNames[static_cast<std::size_t>(i)])
      card_fail(card_path, "classes[" + std::to_string(i) + "] must be '" + kCellNames[static_cast<std::size_t>(i)] +
                               "' (the anv1::Cell order), got " + clip_for_message(n.dump()));
    c.classes[static_cast<std::size_t>(i)] = n.get<std::string>();
  }

  const json& input = field(j, "input", card_path, "");
  if (!input.is_object()) card_fail(card_path, "field 'input' must be an object");
  c.input_name = get_string(input, "name", card_path, "input.");
  double w = get_number(input, "width", card_path, "input."), h = get_number(input, "height", card_path, "input.");
  if (w < 8 || w > 4096 || h < 8 || h > 4096 || w != std::floor(w) || h != std::floor(h))
    card_fail(card_path, "input.width and input.height must be integers in [8, 4096]");
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
  if (get_number(input, "channels", card_path, "input.") != 3) card_fail(card_path, "input.channels must be 3");
  c.channel_order = get_string(input, "channel_order", card_path, "input.");
  if (c.channel_order != "RGB") card_fail(card_path, "input.channel_order must be \"RGB\", got \"" + clip_for_message(c.channel_order) + "\"");
  if (get_string(input, "layout", card_path, "input.") != "NCHW") card_fail(card_path, "input.layout must be \"NCHW\"");
  c.scale = static_cast<float>(get_number(input, "scale", card_path, "input."));
  if (!(c.scale > 0)) card_fail(card_path, "input.scale must be > 0");
  c.mean = get_triple(input, "mean", card_path);
  c.std = get_triple(input, "std", card_path);
  for (float s : c.std)
    if (!(s > 0)) card_fail(card_path, "input.std entries must be > 0");

  const json& output = field(j, "output", card_path, "");
  if (!output.is_object()) card_fail(card_path, "field 'output' must be an object");
  c.output_name = get_string(output, "name", card_path, "output.");

  // Provenance: informative, so optional.
  if (auto m = j.find("metrics"); m != j.end() && m->is_object()) {
    c.train_accuracy = m->value("train_accuracy", 0.0);
    c.val_accuracy = m->value("val_accuracy", 0.0);
    if (auto t = m->find("fresh_test"); t != m->end() && t->is_object()) c.test_accuracy = t->value("accuracy", -1.0);
  }
  if (auto d = j.find("dataset"); d != j.end() && d->is_object()) {
    c.dataset_count = d->value("count", 0L);
    if (d->contains("seed") && (*d)["seed"].is_number_integer()) c.dataset_seed = (*d)["seed"].get<std::int64_t>();
    if (d->contains("test_seed") && (*d)["test_seed"].is_number_integer())
      c.test_seed = (*d)["test_seed"].get<std::int64_t>();
  }
  return c;
}

ModelCard read_card(const std::filesystem::path& card_path) {
  std::string text;
  try {
    text = read_file(card_path, kMaxCardBytes);
  } catch (const FileError& e) {
    throw ModelError("model card '" + card_path.string() + "' " + e.reason());
  }
  return parse_card(text, card_path);
}

}  // namespace anv1::locnet
