// The CLI's JSON files (see cli.hpp): written pretty and atomically; read bounded in size and depth,
// a malformed file being bad input. No CLI parsing here, so that the fuzz target compiles it alone.
#include <nlohmann/json.hpp>

#include "anv1/core/files.hpp"
#include "anv1/core/json_text.hpp"
#include "cli.hpp"

namespace anv1::cli {

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  anv1::atomic_write_file(path, j.dump(2) + "\n");
}

nlohmann::json parse_json_text(const std::string& text, const std::string& what) {
  if (const std::string too_deep = anv1::json_depth_problem(text); !too_deep.empty())
    throw UsageError(what + " " + too_deep);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(what + " is not valid JSON: " + e.what());
  }
}

nlohmann::json read_json(const std::filesystem::path& path) {
  // Run folders' JSON files are small; 64 MiB bounds a file that is not one.
  return parse_json_text(anv1::read_file(path, 64ULL << 20), "'" + path.string() + "'");
}

}  // namespace anv1::cli
