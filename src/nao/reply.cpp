// Replies and errors: what answers a call.
#include "anv1/nao/reply.hpp"

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

using Kind = Type::Kind;

Message reply_to(const Message& call, MessageType type, std::string body) {
  Message r;
  r.header = call.header;
  r.header.type = type;
  r.header.flags = 0;
  r.body = std::move(body);
  return r;
}

Value decode_reply(const Message& reply, const Type& ret, const DecodeLimits& limits) {
  if (reply.header.flags & kFlagDynamicPayload) return decode(reply.body, Type::of(Kind::Dynamic), limits);
  if (ret.kind == Kind::Void) return Value();
  return decode(reply.body, ret, limits);
}

std::string encode_error_text(std::string_view text) {
  return encode(Value(std::string(text)), Type::of(Kind::Dynamic));
}

std::string error_text(const Message& m) {
  try {
    Value v = decode(m.body, Type::of(Kind::Dynamic));
    if (v.is_bytes()) return v.to_bytes();
    return v.to_text();
  } catch (const ProtocolError&) {
    return "(an error reply of " + std::to_string(m.body.size()) + " bytes that does not decode)";
  }
}

}  // namespace anv1::nao
