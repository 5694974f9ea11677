#pragma once
/// \file Bounds on JSON text before a parser sees it, and on a value's text inside a message.
///
/// A JSON parser builds any depth, but printing or walking the result recurses once per level: 100,000
/// nested '[' take the stack down when a message prints the bad value. Every JSON the project reads
/// (schedules, model cards, run folders' config.json and summary.json, dataset.json) is checked with
/// json_nesting_depth() first and refused above kMaxJsonDepth; values quoted in an error message go
/// through clip_for_message(), so that the message stays one short line whatever the file holds.
/// Plain functions of the text, without the parser: the core does not depend on one.

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace anv1 {

/// The deepest nesting any file the project reads needs is 4 (a schedule's phases[i].object.size);
/// 64 leaves room for what other tools write and keeps every walk of the value shallow.
constexpr std::size_t kMaxJsonDepth = 64;

/// The deepest nesting of arrays and objects in `text`, counting brackets outside strings (escapes
/// honoured). Linear, no allocation; for text that is not valid JSON it still returns a bound, and the
/// parser reports what is wrong with it.
inline std::size_t json_nesting_depth(std::string_view text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

/// The empty string when `text` nests at most `max_depth` levels, else the reason in the house form,
/// "nests arrays or objects N levels deep (at most 64)".
inline std::string json_depth_problem(std::string_view text, std::size_t max_depth = kMaxJsonDepth) {
  const std::size_t d = json_nesting_depth(text);
  if (d <= max_depth) return {};
  return "nests arrays or objects " + std::to_string(d) + " levels deep (at most " + std::to_string(max_depth) + ")";
}

/// `text` fit for one line of a message: control characters (NUL, newline, escape...) as \xHH, and at
/// most `max_chars` characters of it, the rest replaced by "... (N bytes)".
inline std::string clip_for_message(std::string_view text, std::size_t max_chars = 80) {
  std::string out;
  std::size_t i = 0;
  for (; i < text.size() && out.size() < max_chars; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace anv1
