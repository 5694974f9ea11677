// libFuzzer target for the JSON files the project reads (schedules, model cards, run folders' JSON).
// Built only with clang (see fuzz/CMakeLists.txt):
//   ninja -C build-fuzz anv1_fuzz_json && build-fuzz/fuzz/anv1_fuzz_json -max_total_time=60
#include <cstddef>
#include <cstdint>

#include "fuzz_json_entry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return anv1::cli::fuzz_json(data, size);
}
