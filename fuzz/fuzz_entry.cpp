// The decoders' fuzz entry point (see fuzz_entry.hpp).
#include "fuzz_entry.hpp"

#include <algorithm>
#include <string_view>

#include "anv1/nao/camera.hpp"
#include "anv1/nao/capabilities.hpp"
#include "anv1/nao/codec.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/message.hpp"
#include "anv1/nao/meta_object.hpp"
#include "anv1/nao/reply.hpp"
#include "anv1/nao/service_info.hpp"
#include "anv1/nao/simulation_service.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

int fuzz_decoders(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  static const char* const kSignatures[] = {
      "m", "{sm}", "[f]", "[m]", "(sIsI[s]ss)", "(sIsI[s]s)", "+[d]", "({I(ss)}r)", "[[(bcCwWiIlLfd)]]", nullptr};
  // Signature text.
  try {
    Type t = Type::parse(in.substr(0, 256));
    (void)t.signature();
  } catch (const ProtocolError&) {
  }
  // Values under fixed signatures, and under the first byte's length of the input as a signature.
  for (const char* const* s = kSignatures; *s; ++s) {
    try {
      Value v = decode(in, Type::parse(*s));
      (void)v.to_text();
      (void)encode(v);
    } catch (const ProtocolError&) {
    }
  }
  if (size > 1) {
    std::size_t n = std::min<std::size_t>(data[0], size - 1);
    try {
      Type t = Type::parse(in.substr(1, n));
      std::size_t used = 0;
      Value v = decode_prefix(in.substr(1 + n), t, used);
      (void)v.to_text();
    } catch (const ProtocolError&) {
    }
  }
  // Framing, in two chunks so that the split path runs too.
  try {
    MessageStreamReader r(1u << 16);
    r.feed(in.substr(0, size / 2));
    r.feed(in.substr(size / 2));
    while (r.has_message()) {
      Message m = r.pop();
      (void)error_text(m);
    }
  } catch (const ProtocolError&) {
  }
  // The protocol's records.
  try {
    (void)decode_meta_object(in);
  } catch (const ProtocolError&) {
  }
  for (bool with_uid : {true, false}) {
    try {
      (void)decode_service_info(in, with_uid);
    } catch (const ProtocolError&) {
    }
  }
  try {
    (void)decode_capability_map(in);
  } catch (const ProtocolError&) {
  }
  try {
    (void)ground_truth_from_value(decode(in, Type::of(Type::Kind::Dynamic)));
  } catch (const ProtocolError&) {
  }
  try {
    (void)image_from_alimage(decode(in, Type::of(Type::Kind::Dynamic)));
  } catch (const ProtocolError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

}  // namespace anv1::nao
