// Framing: the 28-byte header, its checks, and the incremental reader.
#include <gtest/gtest.h>

#include "anv1/nao/errors.hpp"
#include "anv1/nao/message.hpp"

using namespace anv1::nao;

namespace {
Message call_message(std::string body) {
  Message m;
  m.header.id = 5;
  m.header.type = MessageType::Call;
  m.header.flags = kFlagDynamicPayload;
  m.header.service = 1;
  m.header.object = 1;
  m.header.action = 100;
  m.body = std::move(body);
  return m;
}
}  // namespace

TEST(Header, GoldenBytesFollowTheReferenceLayout) {
  std::string b = encode_message(call_message("ab"));
  ASSERT_EQ(b.size(), 30u);
  const std::string want("\x42\xde\xad\x42" "\x05\0\0\0" "\x02\0\0\0" "\0\0" "\x01" "\x01" "\x01\0\0\0" "\x01\0\0\0"
                         "\x64\0\0\0" "ab", 30);
  EXPECT_EQ(b, want);
}

TEST(Header, ParsesWhatWasEncoded) {
  std::string b = encode_message(call_message("xyz"));
  MessageHeader h = parse_header(b);
  EXPECT_EQ(h.id, 5u);
  EXPECT_EQ(h.size, 3u);
  EXPECT_EQ(h.type, MessageType::Call);
  EXPECT_EQ(h.flags, kFlagDynamicPayload);
  EXPECT_EQ(h.action, 100u);
}

TEST(Header, WrongMagicIsAProtocolErrorNamingTheBytes) {
  std::string b = encode_message(call_message(""));
  b[0] = 'G';
  try {
    parse_header(b);
    FAIL();
  } catch (const ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("wrong magic 47 de ad 42"), std::string::npos) << e.what();
  }
}

TEST(Header, SizeOverTheLimitIsRefusedBeforeTheBody) {
  MessageHeader h;
  h.type = MessageType::Reply;
  h.size = 0xC0000000u;  // 3 GiB announced
  std::string b = encode_header(h);
  EXPECT_THROW(parse_header(b, kDefaultMaxBody), ProtocolError);
  EXPECT_NO_THROW(parse_header(b, 0xffffffffu));
}

TEST(Header, UnknownVersionOrTypeIsRefused) {
  std::string b = encode_message(call_message(""));
  b[12] = 1;
  EXPECT_THROW(parse_header(b), ProtocolError);
  b = encode_message(call_message(""));
  b[14] = 9;
  EXPECT_THROW(parse_header(b), ProtocolError);
  EXPECT_THROW(parse_header(b.substr(0, 27)), ProtocolError);
}

TEST(StreamReader, ReassemblesMessagesSplitAtEveryByte) {
  std::string stream = encode_message(call_message("hello")) + encode_message(call_message("")) +
                       encode_message(call_message("world!"));
  MessageStreamReader r;
  std::vector<Message> got;
  for (char c : stream) {
    r.feed(std::string_view(&c, 1));
    while (r.has_message()) got.push_back(r.pop());
  }
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].body, "hello");
  EXPECT_EQ(got[1].body, "");
  EXPECT_EQ(got[2].body, "world!");
  EXPECT_EQ(r.buffered(), 0u);
}

TEST(StreamReader, AGiganticSizeThrowsAtTheHeaderWithoutBuffering) {
  MessageHeader h;
  h.type = MessageType::Call;
  h.size = 0xFFFFFFF0u;
  MessageStreamReader r(1u << 20);
  EXPECT_THROW(r.feed(encode_header(h)), ProtocolError);
  EXPECT_LE(r.buffered(), kHeaderSize);
}
