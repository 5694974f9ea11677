#pragma once
/// \file The qi messaging value codec: a Value to bytes and back, driven by a type signature
/// (docs/naoqi_protocol.md, "Values"). Layer 1 of the NAOqi client; knows nothing of sockets.
///
/// Encoding converts a value to what the peer declared (a double sent where `f` is declared goes
/// out as 4 bytes); decoding keeps each value's exact wire type and never allocates more than the
/// input bytes can justify.

#include <cstddef>
#include <string>
#include <string_view>

#include "anv1/nao/signature.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

/// Limits the decoder enforces, so that hostile bytes cannot make it recurse or allocate unboundedly.
struct DecodeLimits {
  int max_depth = 64;                       ///< nesting of containers and dynamics
  std::size_t max_signature_bytes = 4096;   ///< a dynamic's embedded signature
  std::size_t max_zero_size_elements = 4096;  ///< count of a list of zero-byte elements (e.g. `[()]`)
};

/// Appends `v` encoded as type `t` to `out`, converting numbers, strings and containers to what `t`
/// declares; a value sent as `m` carries its own signature. Throws ProtocolError when `v` does not
/// fit `t` (a string where a number is declared, an integer out of range, a wrong tuple arity).
void encode(const Value& v, const Type& t, std::string& out);
/// `encode` into a new string.
std::string encode(const Value& v, const Type& t);
/// Encodes `v` with its own type.
std::string encode(const Value& v);

/// Decodes one value of type `t` from the front of `bytes`; sets `consumed` to the bytes used.
/// Throws ProtocolError on truncated or malformed input; never allocates more than the input can
/// justify.
Value decode_prefix(std::string_view bytes, const Type& t, std::size_t& consumed, const DecodeLimits& limits = {});
/// Decodes exactly one value of type `t` filling all of `bytes` (trailing bytes are a ProtocolError).
Value decode(std::string_view bytes, const Type& t, const DecodeLimits& limits = {});

}  // namespace anv1::nao
