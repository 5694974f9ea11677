#pragma once
/// \file The JSON readers' fuzz entry point, shared by the libFuzzer target anv1_fuzz_json (fuzz/,
/// clang only) and a GoogleTest that feeds it random and mutated files with any compiler.

#include <cstddef>
#include <cstdint>

namespace anv1::cli {

/// Runs every JSON reader of the project on `data` as the file's text: the depth bound and the
/// message clipping (json_text.hpp), a lifelong schedule (parse_schedule), a LocNet model card
/// (parse_card) and a run folder's config.json or summary.json (parse_json_text, then every value
/// quoted as a message would quote it). Readers may throw their bad-input errors (UsageError,
/// ModelCardError; caught here); anything else (a crash, another exception, a sanitizer report) is a
/// bug. Returns 0. (dataset.json is read by no C++: tools/locnet's Python reads it.)
int fuzz_json(const std::uint8_t* data, std::size_t size);

}  // namespace anv1::cli
