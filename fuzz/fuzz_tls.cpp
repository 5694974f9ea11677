// libFuzzer target for the client's TLS transport (handshake, records, qi messages over TLS). Built
// only with clang (see fuzz/CMakeLists.txt):
//   ninja -C build-fuzz anv1_fuzz_tls && build-fuzz/fuzz/anv1_fuzz_tls -max_total_time=10 -max_len=4096
#include <cstddef>
#include <cstdint>

#include "fuzz_tls_entry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return anv1::nao::fuzz_tls_client(data, size);
}
