// The value codec: signatures, golden bytes for every type the robot uses, round trips, the robust
// accessors and the decoder's bounds.
#include <gtest/gtest.h>

#include <limits>

#include "anv1/nao/codec.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/signature.hpp"
#include "anv1/nao/value.hpp"

using namespace anv1::nao;
using Kind = Type::Kind;

namespace {

std::string hex(const std::string& s) {
  static const char* d = "0123456789abcdef";
  std::string out;
  for (unsigned char c : s) {
    if (!out.empty()) out += ' ';
    out += d[c >> 4];
    out += d[c & 15];
  }
  return out;
}

std::string enc(const Value& v, const char* sig) { return hex(encode(v, Type::parse(sig))); }

}  // namespace

TEST(Signature, ParsesAndPrintsEveryKind) {
  for (const char* s : {"v", "b", "c", "C", "w", "W", "i", "I", "l", "L", "f", "d", "s", "r", "m", "[f]", "{sm}",
                        "(mmf)", "+[d]", "[{s[m]}]", "()", "(sIsI[s]ss)<ServiceInfo,name,serviceId,machineId,"
                        "processId,endpoints,sessionId,objectUid>"})
    EXPECT_EQ(Type::parse(s).signature(), s);
}

TEST(Signature, KeepsTupleAnnotationNamesAndFields) {
  Type t = Type::parse("(Iss)<MetaSignal,uid,name,signature>");
  EXPECT_EQ(t.name, "MetaSignal");
  ASSERT_EQ(t.field_names.size(), 3u);
  EXPECT_EQ(t.field_names[2], "signature");
  EXPECT_TRUE(t.same_shape(Type::parse("(Iss)")));
  EXPECT_FALSE(t.same_shape(Type::parse("(IsI)")));
}

TEST(Signature, ParsesNestedAnnotations) {
  Type t = Type::parse("({I(Iss[(ss)<P,name,description>])<M,a,b,c,d>}s)<O,methods,description>");
  EXPECT_EQ(t.name, "O");
  EXPECT_EQ(t.children[0].children[1].name, "M");
  EXPECT_EQ(t.children[0].children[1].children[3].children[0].name, "P");
}

TEST(Signature, RejectsMalformedOnes) {
  for (const char* s : {"", "[f", "{s}", "(ii", "q", "[f]]", "(i)<Name", "+"}) EXPECT_THROW(Type::parse(s), ProtocolError) << s;
  EXPECT_THROW(Type::parse(std::string(100, '[') + "f" + std::string(100, ']')), ProtocolError);
}

TEST(GoldenBytes, EveryScalarWidth) {
  EXPECT_EQ(enc(Value(true), "b"), "01");
  EXPECT_EQ(enc(Value(-2), "c"), "fe");
  EXPECT_EQ(enc(Value(200), "C"), "c8");
  EXPECT_EQ(enc(Value(-2), "w"), "fe ff");
  EXPECT_EQ(enc(Value(0xbeef), "W"), "ef be");
  EXPECT_EQ(enc(Value(-2), "i"), "fe ff ff ff");
  EXPECT_EQ(enc(Value(0xdeadbeefu), "I"), "ef be ad de");
  EXPECT_EQ(enc(Value(std::int64_t{-2}), "l"), "fe ff ff ff ff ff ff ff");
  EXPECT_EQ(enc(Value(std::numeric_limits<std::uint64_t>::max()), "L"), "ff ff ff ff ff ff ff ff");
  EXPECT_EQ(enc(Value(1.0f), "f"), "00 00 80 3f");
  EXPECT_EQ(enc(Value(1.0), "d"), "00 00 00 00 00 00 f0 3f");
}

TEST(GoldenBytes, StringsRawListsMapsTuplesOptionals) {
  EXPECT_EQ(enc(Value("HeadYaw"), "s"), "07 00 00 00 48 65 61 64 59 61 77");
  EXPECT_EQ(enc(Value::raw(std::string("\x00\x01", 2)), "r"), "02 00 00 00 00 01");
  EXPECT_EQ(enc(Value::floats({0.5f, -1.0f}), "[f]"), "02 00 00 00 00 00 00 3f 00 00 80 bf");
  EXPECT_EQ(enc(Value::map(Type::of(Kind::String), Type::of(Kind::Int32), {{Value("a"), Value(1)}}), "{si}"),
            "01 00 00 00 01 00 00 00 61 01 00 00 00");
  EXPECT_EQ(enc(Value::tuple({Value(1u), Value("x")}), "(Is)<T,id,name>"), "01 00 00 00 01 00 00 00 78");
  EXPECT_EQ(enc(Value::optional(Type::of(Kind::Int8), Value(-1)), "+c"), "01 ff");
  EXPECT_EQ(enc(Value::optional(Type::of(Kind::Int8), std::nullopt), "+c"), "00");
}

TEST(GoldenBytes, DynamicCarriesItsSignature) {
  EXPECT_EQ(enc(Value(0.5f), "m"), "01 00 00 00 66 00 00 00 3f");
  // A dynamic holding a list of dynamics, as getImageRemote returns.
  Value nested = Value::list(Type::of(Kind::Dynamic), {Value::dynamic(Value(7)), Value::dynamic(Value("a"))});
  EXPECT_EQ(enc(nested, "m"),
            "03 00 00 00 5b 6d 5d 02 00 00 00 01 00 00 00 69 07 00 00 00 01 00 00 00 73 01 00 00 00 61");
}

TEST(GoldenBytes, CapabilityMapAsLibqiSendsIt) {
  // From a capture of libqi 4.0.3 answering authenticate (first entry, then __qi_auth_state).
  Value caps = Value::map(Type::of(Kind::String), Type::of(Kind::Dynamic),
                          {{Value("ClientServerSocket"), Value::dynamic(Value(true))},
                           {Value("__qi_auth_state"), Value::dynamic(Value(3u))}});
  EXPECT_EQ(enc(caps, "{sm}"),
            "02 00 00 00 12 00 00 00 43 6c 69 65 6e 74 53 65 72 76 65 72 53 6f 63 6b 65 74 01 00 00 00 62 01 "
            "0f 00 00 00 5f 5f 71 69 5f 61 75 74 68 5f 73 74 61 74 65 01 00 00 00 49 03 00 00 00");
}

TEST(RoundTrip, EveryTypeDecodesToWhatWasEncoded) {
  Value v = Value::tuple({Value(true), Value::integer(Kind::Int8, -5), Value::unsigned_integer(Kind::UInt8, 250),
                          Value::integer(Kind::Int16, -300), Value::unsigned_integer(Kind::UInt16, 60000), Value(-70000),
                          Value(4000000000u), Value(std::int64_t{-5000000000}), Value(std::uint64_t{1} << 63),
                          Value(0.25f), Value(1e300), Value("text"), Value::raw(std::string("\xff\x00zz", 4)),
                          Value::strings({"HeadYaw", "HeadPitch"}),
                          Value::map(Type::of(Kind::String), Type::of(Kind::Dynamic),
                                     {{Value("k"), Value::dynamic(Value::dynamic(Value::floats({1, 2})))}}),
                          Value::optional(Type::of(Kind::Double), Value(2.0))});
  std::string bytes = encode(v);
  Value back = decode(bytes, v.type());
  EXPECT_EQ(encode(back), bytes);
  EXPECT_EQ(back.type().signature(), v.type().signature());
  const auto& f = back.items();
  EXPECT_EQ(f[1].to_int(), -5);
  EXPECT_EQ(f[4].to_int(), 60000);
  EXPECT_EQ(f[8].to_uint(), std::uint64_t{1} << 63);
  EXPECT_DOUBLE_EQ(f[10].to_double(), 1e300);
  EXPECT_EQ(f[12].to_bytes(), std::string("\xff\x00zz", 4));
  EXPECT_EQ(f[14].find("k")->items()[1].to_double(), 2.0);  // through two dynamics
  EXPECT_EQ(f[15].optional_value()->to_double(), 2.0);
}

TEST(RoundTrip, NestedDynamicsKeepTheirInnerSignatures) {
  Value deep = Value::dynamic(Value::list(Type::of(Kind::Dynamic),
                                          {Value::dynamic(Value::list(Type::of(Kind::Dynamic), {Value::dynamic(Value(1.5))})),
                                           Value::dynamic(Value::raw("abc"))}));
  std::string b = encode(deep, Type::of(Kind::Dynamic));
  Value back = decode(b, Type::of(Kind::Dynamic));
  EXPECT_EQ(back.unwrap().type().signature(), "[m]");
  EXPECT_EQ(back.items()[0].items()[0].unwrap().type().kind, Kind::Double);
  EXPECT_EQ(back.items()[1].to_bytes(), "abc");
  EXPECT_EQ(encode(back, Type::of(Kind::Dynamic)), b);
}

TEST(RobustAccessors, AcceptAnyNumericWidthWhereANumberIsExpected) {
  for (const char* sig : {"c", "C", "w", "W", "i", "I", "l", "L", "f", "d"}) {
    Value v = decode(encode(Value(7), Type::parse(sig)), Type::parse(sig));
    EXPECT_DOUBLE_EQ(v.to_double(), 7.0) << sig;
    EXPECT_EQ(v.to_int(), 7) << sig;
    Value dyn = decode(encode(Value(7), Type::parse("m")), Type::parse("m"));  // as a dynamic too
    EXPECT_EQ(dyn.to_int(), 7);
  }
  EXPECT_THROW(Value("x").to_double(), ProtocolError);
  EXPECT_THROW(Value(0.5).to_int(), ProtocolError);  // not integral
  EXPECT_EQ(Value::raw("ab").to_bytes(), "ab");        // r or s where bytes are expected
}

TEST(Encode, ConvertsToTheDeclaredType) {
  // A double sent where the peer declared f; an int32 where it declared l.
  EXPECT_EQ(enc(Value(0.5), "f"), "00 00 00 3f");
  EXPECT_EQ(enc(Value(1), "l"), "01 00 00 00 00 00 00 00");
  EXPECT_EQ(enc(Value("s"), "r"), "01 00 00 00 73");
  EXPECT_EQ(enc(Value(1), "b"), "01");
}

TEST(Encode, RefusesValuesThatDoNotFit) {
  EXPECT_THROW(encode(Value(300), Type::parse("c")), ProtocolError);
  EXPECT_THROW(encode(Value(-1), Type::parse("I")), ProtocolError);
  EXPECT_THROW(encode(Value(std::numeric_limits<std::uint64_t>::max()), Type::parse("l")), ProtocolError);
  EXPECT_THROW(encode(Value("x"), Type::parse("f")), ProtocolError);
  EXPECT_THROW(encode(Value(1.5), Type::parse("i")), ProtocolError);
  EXPECT_THROW(encode(Value::tuple({Value(1)}), Type::parse("(ii)")), ProtocolError);
  EXPECT_THROW(Value::integer(Kind::UInt8, 256), ProtocolError);
}

TEST(Decode, TruncatedInputIsAProtocolError) {
  std::string b = encode(Value::strings({"HeadYaw"}));
  for (std::size_t n = 0; n < b.size(); ++n) EXPECT_THROW(decode(b.substr(0, n), Type::parse("[s]")), ProtocolError);
  EXPECT_THROW(decode(b + "x", Type::parse("[s]")), ProtocolError);  // trailing bytes
}

TEST(Decode, AGiganticCountOrLengthFailsWithoutAllocating) {
  // 0xffffffff elements / bytes announced, 8 bytes present: refused before any reserve().
  EXPECT_THROW(decode(std::string("\xff\xff\xff\xff\x01\x02\x03\x04", 8), Type::parse("[d]")), ProtocolError);
  EXPECT_THROW(decode(std::string("\xff\xff\xff\xff\x01\x02\x03\x04", 8), Type::parse("s")), ProtocolError);
  EXPECT_THROW(decode(std::string("\xff\xff\xff\xff", 4), Type::parse("[()]")), ProtocolError);  // zero-size elements
  EXPECT_THROW(decode(std::string("\xff\xff\xff\xff", 4), Type::parse("{sm}")), ProtocolError);
}

TEST(Decode, DeepDynamicNestingIsBounded) {
  // A dynamic whose signature is "m", nested 100 times, then an int: refused past max_depth.
  std::string b;
  for (int k = 0; k < 100; ++k) b += std::string("\x01\x00\x00\x00m", 5);
  b += std::string("\x01\x00\x00\x00i\x07\x00\x00\x00", 9);
  EXPECT_THROW(decode(b, Type::parse("m")), ProtocolError);
  DecodeLimits generous;
  generous.max_depth = 200;
  EXPECT_EQ(decode(b, Type::parse("m"), generous).to_int(), 7);
}

TEST(Decode, ADynamicWithAMalformedSignatureIsAProtocolError) {
  EXPECT_THROW(decode(std::string("\x02\x00\x00\x00[f", 6), Type::parse("m")), ProtocolError);
  EXPECT_THROW(decode(std::string("\xff\xff\x00\x00", 4), Type::parse("m")), ProtocolError);  // signature too long
}

TEST(Decode, ObjectsAreRefusedClearly) {
  EXPECT_THROW(decode(std::string(4, '\0'), Type::parse("o")), ProtocolError);
}

TEST(Text, RendersForHumans) {
  Value v = Value::list(Type::of(Kind::Dynamic), {Value::dynamic(Value(1)), Value::dynamic(Value("a")),
                                                  Value::dynamic(Value::raw("xyz"))});
  EXPECT_EQ(v.to_text(), "[1, \"a\", <raw 3 bytes>]");
}
