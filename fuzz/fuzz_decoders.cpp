// libFuzzer target for the qi messaging decoders. Built only with clang (see fuzz/CMakeLists.txt):
//   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DANV1_BUILD_TESTS=OFF -DANV1_BUILD_BENCH=OFF
//   ninja -C build-fuzz anv1_fuzz_decoders && build-fuzz/fuzz/anv1_fuzz_decoders -max_total_time=60
// (the top-level CMakeLists.txt includes this folder with add_subdirectory(fuzz)).
#include <cstddef>
#include <cstdint>

#include "fuzz_entry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return anv1::nao::fuzz_decoders(data, size);
}
