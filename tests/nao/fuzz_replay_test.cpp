// The fuzz entry points, exercised with any compiler: random bytes and byte-level mutations of
// valid messages, for the decoders and for the TLS transport. A crash, an exception other than the
// documented ones or (in the ASan build) a memory error fails.
#include <gtest/gtest.h>

#include <chrono>

#include "anv1/core/rng.hpp"
#include "anv1/nao/capabilities.hpp"
#include "anv1/nao/codec.hpp"
#include "anv1/nao/message.hpp"
#include "anv1/nao/meta_object.hpp"
#include "anv1/nao/service_info.hpp"
#include "anv1/nao/simulation_service.hpp"
#include "anv1/nao/value.hpp"
#include "fuzz_entry.hpp"
#include "fuzz_tls_entry.hpp"

using namespace anv1::nao;

TEST(FuzzReplay, RandomBytesNeverCrashTheDecoders) {
  anv1::Rng rng(12345);
  std::string buf;
  for (int k = 0; k < 3000; ++k) {
    buf.resize(rng.next() % 200);
    for (char& c : buf) c = static_cast<char>(rng.next());
    EXPECT_EQ(fuzz_decoders(reinterpret_cast<const std::uint8_t*>(buf.data()), buf.size()), 0);
  }
}

TEST(FuzzReplay, MutatedValidInputsNeverCrashTheDecoders) {
  MetaObject meta;
  meta.methods = {{100, "[f]", "getAngles", "(mb)", "d"}, {101, "v", "setAngles", "(mmf)", ""}};
  ServiceInfo si{"ALMotion", 2, "m", 1, {"tcp://127.0.0.1:9559"}, "s", "uid"};
  Value img = Value::list(Type::of(Type::Kind::Dynamic),
                          {Value::dynamic(Value(2)), Value::dynamic(Value(1)), Value::dynamic(Value(3)),
                           Value::dynamic(Value(11)), Value::dynamic(Value(0)), Value::dynamic(Value(0)),
                           Value::dynamic(Value::raw("abcdef"))});
  Message msg;
  msg.header.type = MessageType::Reply;
  msg.body = encode(Value("err"), Type::parse("m"));
  CapabilityMap caps{{{"MessageFlags", Value(true)}, {kAuthStateKey, Value(3u)}}};
  anv1::GroundTruth truth;
  truth.cell = anv1::Cell::Left;
  const std::vector<std::string> seeds = {encode_meta_object(meta),
                                          encode_service_info(si),
                                          encode_service_info(si, false),
                                          encode_capability_map(caps),
                                          encode(ground_truth_value(truth), Type::parse("m")),
                                          encode(img, Type::parse("m")),
                                          encode_message(msg)};
  anv1::Rng rng(777);
  for (const std::string& seed : seeds) {
    EXPECT_EQ(fuzz_decoders(reinterpret_cast<const std::uint8_t*>(seed.data()), seed.size()), 0);
    for (int k = 0; k < 1500; ++k) {
      std::string b = seed;
      for (int flips = 1 + static_cast<int>(rng.next() % 4); flips > 0; --flips)
        b[rng.next() % b.size()] = static_cast<char>(rng.next());
      if (rng.next() % 4 == 0) b.resize(rng.next() % (b.size() + 1));
      EXPECT_EQ(fuzz_decoders(reinterpret_cast<const std::uint8_t*>(b.data()), b.size()), 0);
    }
  }
}

// Either peer the TLS entry plays: raw bytes instead of a server's handshake (even first byte), and
// a real TLS server sending random or mutated qi messages in records of every size (odd). Each input
// must end long before the entry's 2 s deadline: a peer that has closed cannot make the client wait.
TEST(FuzzReplay, TheTlsTransportTakesAnyServerBytes) {
  anv1::Rng rng(2024);
  Message msg;
  msg.header.type = MessageType::Reply;
  msg.header.id = 1;
  msg.body = encode(Value("a reply"), Type::parse("m"));
  const std::string valid = encode_message(msg) + encode_message(msg);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 240; ++k) {
    std::string b;
    if (k % 3 == 2) {  // a real server, two valid messages with a few bytes changed
      b = std::string(1, '\x01') + static_cast<char>(rng.next()) + valid;
      for (int flips = static_cast<int>(rng.next() % 3); flips > 0; --flips)
        b[2 + rng.next() % valid.size()] = static_cast<char>(rng.next());
    } else {
      b.resize(1 + rng.next() % 300);
      for (char& c : b) c = static_cast<char>(rng.next());
      // Raw bytes that start as a TLS handshake record, so that OpenSSL reads on into them.
      if (k % 3 == 0 && b.size() > 6) b.replace(0, 4, std::string("\x00\x16\x03\x03", 4));
    }
    const auto t = std::chrono::steady_clock::now();
    EXPECT_EQ(fuzz_tls_client(reinterpret_cast<const std::uint8_t*>(b.data()), b.size()), 0);
    EXPECT_LT(std::chrono::steady_clock::now() - t, std::chrono::seconds(1)) << "input " << k;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
}
