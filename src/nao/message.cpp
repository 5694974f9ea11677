// qi messaging framing.
#include "anv1/nao/message.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

namespace {

template <typename T>
void put(std::string& out, T x) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  out.append(b, sizeof(T));
}
template <typename T>
T get(const char* p) {
  T x;
  std::memcpy(&x, p, sizeof(T));
  return x;
}

}  // namespace

std::string encode_header(const MessageHeader& h) {
  std::string out;
  out.reserve(kHeaderSize);
  put<std::uint32_t>(out, kMagic);
  put<std::uint32_t>(out, h.id);
  put<std::uint32_t>(out, h.size);
  put<std::uint16_t>(out, h.version);
  put<std::uint8_t>(out, static_cast<std::uint8_t>(h.type));
  put<std::uint8_t>(out, h.flags);
  put<std::uint32_t>(out, h.service);
  put<std::uint32_t>(out, h.object);
  put<std::uint32_t>(out, h.action);
  return out;
}

std::string encode_message(MessageHeader h, std::string_view body) {
  if (body.size() > 0xffffffffu) throw ProtocolError("message body over 4 GiB cannot be framed");
  h.size = static_cast<std::uint32_t>(body.size());
  std::string out;
  out.reserve(kHeaderSize + body.size());
  out += encode_header(h);
  out += body;
  return out;
}

std::string encode_message(const Message& m) { return encode_message(m.header, m.body); }

MessageHeader parse_header(std::string_view b, std::uint32_t max_body) {
  if (b.size() < kHeaderSize)
    throw ProtocolError("message header of " + std::to_string(b.size()) + " bytes, expected 28");
  const char* p = b.data();
  std::uint32_t magic = get<std::uint32_t>(p);
  if (magic != kMagic) {
    char hex[16];
    const auto* u = reinterpret_cast<const unsigned char*>(p);
    std::snprintf(hex, sizeof hex, "%02x %02x %02x %02x", u[0], u[1], u[2], u[3]);
    throw ProtocolError(std::string("wrong magic ") + hex + " (expected 42 de ad 42): not a qi messaging peer");
  }
  MessageHeader h;
  h.id = get<std::uint32_t>(p + 4);
  h.size = get<std::uint32_t>(p + 8);
  h.version = get<std::uint16_t>(p + 12);
  std::uint8_t type = get<std::uint8_t>(p + 14);
  h.flags = get<std::uint8_t>(p + 15);
  h.service = get<std::uint32_t>(p + 16);
  h.object = get<std::uint32_t>(p + 20);
  h.action = get<std::uint32_t>(p + 24);
  if (h.version != 0) throw ProtocolError("unsupported message version " + std::to_string(h.version) + " (expected 0)");
  if (type < 1 || type > 8) throw ProtocolError("unknown message type " + std::to_string(type));
  h.type = static_cast<MessageType>(type);
  if (h.size > max_body)
    throw ProtocolError("message body of " + std::to_string(h.size) + " bytes exceeds the limit of " +
                        std::to_string(max_body) + " bytes");
  return h;
}

MessageStreamReader::MessageStreamReader(std::uint32_t max_body) : max_body_(max_body) {}

void MessageStreamReader::feed(std::string_view bytes) {
  while (!bytes.empty()) {
    if (!have_header_) {
      std::size_t take = std::min(bytes.size(), kHeaderSize - partial_.size());
      partial_.append(bytes.data(), take);
      bytes.remove_prefix(take);
      if (partial_.size() < kHeaderSize) return;
      header_ = parse_header(partial_, max_body_);
      have_header_ = true;
      partial_.clear();
      partial_.reserve(header_.size);  // bounded by max_body_
    }
    std::size_t take = std::min<std::size_t>(bytes.size(), header_.size - partial_.size());
    partial_.append(bytes.data(), take);
    bytes.remove_prefix(take);
    if (partial_.size() == header_.size) {
      ready_.push_back(Message{header_, std::move(partial_)});
      partial_.clear();
      have_header_ = false;
    }
  }
}

Message MessageStreamReader::pop() {
  Message m = std::move(ready_.front());
  ready_.pop_front();
  return m;
}

}  // namespace anv1::nao
