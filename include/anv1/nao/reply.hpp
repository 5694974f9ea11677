#pragma once
/// \file What a Reply or an Error message carries (docs/naoqi_protocol.md, "Messages"): pure
/// functions over messages, no sockets.

#include <string>
#include <string_view>

#include "anv1/nao/codec.hpp"
#include "anv1/nao/message.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

/// A message answering `call` with `type` (Reply, Error, Canceled): the call's id and address, no
/// flags, `body`.
Message reply_to(const Message& call, MessageType type, std::string body);
/// Decodes a Reply body: as a dynamic when the header says so, else as `return_type` (a void
/// return ignores the body).
Value decode_reply(const Message& reply, const Type& return_type, const DecodeLimits& limits = {});
/// The body of an Error message: `text` as a dynamic string.
std::string encode_error_text(std::string_view text);
/// The text an Error message carries (a dynamic string), or a description when it has none.
std::string error_text(const Message& error);

}  // namespace anv1::nao
