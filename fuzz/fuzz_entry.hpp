#pragma once
/// \file The decoders' fuzz entry point, shared by the libFuzzer target (fuzz/, clang only) and a
/// GoogleTest that feeds it random and mutated inputs with any compiler.

#include <cstddef>
#include <cstdint>

namespace anv1::nao {

/// Runs every decoder on `data`: signature parsing, value decoding under several signatures and
/// under a signature taken from the input itself, the message stream reader, and the protocol's
/// records: metaObject, ServiceInfo (6 and 7 fields), the capability map, the ground truth and the
/// camera image array. Decoders may throw ProtocolError (caught here); anything else
/// (a crash, another exception, a sanitizer report) is a bug. Returns 0.
int fuzz_decoders(const std::uint8_t* data, std::size_t size);

}  // namespace anv1::nao
