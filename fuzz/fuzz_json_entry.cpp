// The JSON readers' fuzz entry point (see fuzz_json_entry.hpp).
#include "fuzz_json_entry.hpp"

#include <string>

#include "anv1/core/json_text.hpp"
#include "anv1/locnet/locnet.hpp"
#include "cli.hpp"
#include "lifelong_schedule.hpp"

namespace anv1::cli {

namespace {

// Every value of `j` as a message quotes it, depth first (the depth is bounded: this recursion is too).
void quote_every_value(const nlohmann::json& j) {
  (void)clip_for_message(j.dump());
  if (j.is_structured())
    for (const auto& item : j.items()) {
      (void)clip_for_message(item.key());
      quote_every_value(item.value());
    }
}

}  // namespace

int fuzz_json(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)json_nesting_depth(text);
  (void)json_depth_problem(text);
  (void)clip_for_message(text);
  try {
    (void)parse_schedule(text, "fuzz/schedule.json");
  } catch (const UsageError&) {
  }
  try {
    (void)locnet::parse_card(text, "fuzz/locnet.json");
  } catch (const locnet::ModelCardError&) {
  }
  try {
    quote_every_value(parse_json_text(text, "'fuzz/config.json'"));
  } catch (const UsageError&) {
  }
  return 0;
}

}  // namespace anv1::cli
