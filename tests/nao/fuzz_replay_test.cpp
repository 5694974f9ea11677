// The fuzz entry point, exercised with any compiler: random bytes and byte-level mutations of
// valid messages. A crash, a non-ProtocolError exception or (in the ASan build) a memory error fails.
#include <gtest/gtest.h>

#include "anv1/core/rng.hpp"
#include "anv1/nao/capabilities.hpp"
#include "anv1/nao/codec.hpp"
#include "anv1/nao/message.hpp"
#include "anv1/nao/meta_object.hpp"
#include "anv1/nao/service_info.hpp"
#include "anv1/nao/simulation_service.hpp"
#include "anv1/nao/value.hpp"
#include "fuzz_entry.hpp"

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
