#pragma once
/// \file qi messaging framing: the 28-byte header and a body of bounded size
/// (docs/naoqi_protocol.md, "Messages").
/// Layer 2 of the NAOqi client: plain data and pure functions, no sockets.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>

namespace anv1::nao {

/// Message types (the header's `type` byte).
enum class MessageType : std::uint8_t {
  None = 0, Call = 1, Reply = 2, Error = 3, Post = 4, Event = 5, Capability = 6, Cancel = 7, Canceled = 8
};

/// Header flag: the body is one dynamic value (signature, then value) instead of the declared type.
inline constexpr std::uint8_t kFlagDynamicPayload = 1;
/// Header flag: the call carries its expected return signature (not used by this client).
inline constexpr std::uint8_t kFlagReturnType = 2;

/// The magic that opens every header, as read little-endian from bytes 42 de ad 42.
inline constexpr std::uint32_t kMagic = 0x42adde42u;
/// Bytes in a header.
inline constexpr std::size_t kHeaderSize = 28;
/// Default bound on a message body: far above a 640x480 RGB frame (~0.9 MB), far below memory.
inline constexpr std::uint32_t kDefaultMaxBody = 64u << 20;

/// Well-known addresses.
inline constexpr std::uint32_t kServiceServer = 0;            ///< the connection itself
inline constexpr std::uint32_t kActionAuthenticate = 8;       ///< service 0, object 0
inline constexpr std::uint32_t kServiceDirectory = 1;         ///< service 1, object 1
inline constexpr std::uint32_t kMainObject = 1;               ///< a service's main object
inline constexpr std::uint32_t kActionMetaObject = 2;         ///< on every object

/// A decoded header.
struct MessageHeader {
  std::uint32_t id = 0;       ///< chosen by the caller; a Reply/Error repeats its Call's id
  std::uint32_t size = 0;     ///< body bytes
  std::uint16_t version = 0;  ///< always 0
  MessageType type = MessageType::None;  ///< call, reply, error, ...
  std::uint8_t flags = 0;     ///< kFlagDynamicPayload, kFlagReturnType
  std::uint32_t service = 0;  ///< service id (0 = the connection itself)
  std::uint32_t object = 0;   ///< object id within the service (1 = its main object)
  std::uint32_t action = 0;   ///< method or event id
};

/// A whole message.
struct Message {
  MessageHeader header;  ///< header.size is set from body when encoding
  std::string body;      ///< encoded arguments or result
};

/// The 28 header bytes of `h`.
std::string encode_header(const MessageHeader& h);
/// Header and body, with header.size set from the body; throws ProtocolError on a body over 4 GiB.
std::string encode_message(MessageHeader header, std::string_view body);
/// `m.header` and `m.body`, as encode_message(header, body).
std::string encode_message(const Message& m);
/// Parses 28 header bytes; throws ProtocolError on a wrong magic, an unknown version or type, or a
/// size field above `max_body` (checked before anything is allocated for the body).
MessageHeader parse_header(std::string_view bytes28, std::uint32_t max_body = kDefaultMaxBody);

/// An incremental reader for a byte stream: feed any chunks, pop whole messages. Used by the
/// simulated NAO's non-blocking loop and by the fuzz target; the buffered bytes stay below
/// header + max_body.
class MessageStreamReader {
 public:
  /// `max_body` bounds each message body.
  explicit MessageStreamReader(std::uint32_t max_body = kDefaultMaxBody);
  /// Appends bytes; parses the header as soon as 28 bytes are in, so a bad header throws
  /// ProtocolError here, before its body arrives.
  void feed(std::string_view bytes);
  /// True when a whole message is ready.
  bool has_message() const { return !ready_.empty(); }
  /// Takes the oldest whole message (precondition: has_message()).
  Message pop();
  /// Bytes buffered for the message being read.
  std::size_t buffered() const { return partial_.size(); }
  /// True while a message is under way: some of its bytes have arrived, not all (a whole header
  /// whose body has not begun counts, though nothing of it is buffered).
  bool in_message() const { return have_header_ || !partial_.empty(); }

 private:
  std::uint32_t max_body_;
  std::string partial_;
  bool have_header_ = false;
  MessageHeader header_;
  std::deque<Message> ready_;
};

}  // namespace anv1::nao
