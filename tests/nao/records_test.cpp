// The protocol's records as pure functions: capability map, metaObject, ServiceInfo, replies, the
// ground truth and the camera image array. Each round-trips, and truncated or hostile bytes fail
// with ProtocolError before anything large is allocated.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "anv1/core/image.hpp"
#include "anv1/nao/camera.hpp"
#include "anv1/nao/capabilities.hpp"
#include "anv1/nao/codec.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/meta_object.hpp"
#include "anv1/nao/reply.hpp"
#include "anv1/nao/service_info.hpp"
#include "anv1/nao/simulation_service.hpp"

using namespace anv1::nao;
using Kind = Type::Kind;

namespace {

// Every proper prefix of `bytes` must fail to decode with ProtocolError.
template <typename Decode>
void expect_every_prefix_refused(const std::string& bytes, Decode decode_fn) {
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_THROW(decode_fn(std::string_view(bytes).substr(0, n)), ProtocolError) << "prefix of " << n << " bytes";
}

// A u32 count of 0xffffffff followed by a few bytes: refused by the count check, not by an allocation.
const std::string kHugeCount("\xff\xff\xff\xff\x01\x02\x03\x04", 8);

MetaObject sample_meta() {
  MetaObject m;
  m.methods = {{100, "s", "say", "(s)", "speaks"}, {101, "v", "say", "(ss)", ""}, {102, "[f]", "getAngles", "(mb)", ""}};
  m.signals = {{106, "serviceAdded", "(Is)"}};
  m.description = "a test object";
  return m;
}

ServiceInfo sample_service() {
  return ServiceInfo{"ALMotion", 2, "machine", 1234, {"tcp://127.0.0.1:9559", "tcp://10.0.0.2:9559"}, "session", "uid"};
}

}  // namespace

// ---- capability map ----------------------------------------------------------------------------

TEST(CapabilityMap, BytesAreThoseLibqiSends) {
  // The golden bytes of codec_test's CapabilityMapAsLibqiSendsIt, from a libqi 4.0.3 capture.
  CapabilityMap caps{{{"ClientServerSocket", Value(true)}, {kAuthStateKey, Value(3u)}}};
  const std::string b = encode_capability_map(caps);
  EXPECT_EQ(b, encode(Value::map(Type::of(Kind::String), Type::of(Kind::Dynamic),
                                 {{Value("ClientServerSocket"), Value::dynamic(Value(true))},
                                  {Value("__qi_auth_state"), Value::dynamic(Value(3u))}}),
                      Type::parse("{sm}")));
  EXPECT_EQ(b.size(), 4u + 4 + 18 + 5 + 1 + 4 + 15 + 5 + 4);
}

TEST(CapabilityMap, RoundTripsInOrderWithTheValuesTypes) {
  CapabilityMap caps{{{"MessageFlags", Value(true)}, {kAuthUserKey, Value("nao")}, {kAuthStateKey, Value(2u)}}};
  const std::string b = encode_capability_map(caps);
  CapabilityMap back = decode_capability_map(b);
  ASSERT_EQ(back.entries.size(), 3u);
  EXPECT_EQ(back.entries[1].first, kAuthUserKey);
  EXPECT_EQ(back.find(kAuthUserKey)->to_bytes(), "nao");
  EXPECT_EQ(back.find(kAuthStateKey)->type().kind, Kind::UInt32);
  EXPECT_EQ(back.find(kAuthStateKey)->to_int(), static_cast<int>(AuthState::Continue));
  EXPECT_EQ(back.find("missing"), nullptr);
  EXPECT_EQ(encode_capability_map(back), b);
}

TEST(CapabilityMap, TruncatedOrHostileBytesAreRefused) {
  CapabilityMap caps{{{"ClientServerSocket", Value(true)}, {kAuthStateKey, Value(3u)}}};
  expect_every_prefix_refused(encode_capability_map(caps), [](std::string_view b) { return decode_capability_map(b); });
  EXPECT_THROW(decode_capability_map(kHugeCount), ProtocolError);
  EXPECT_THROW(capability_map_from_value(Value("not a map")), ProtocolError);
}

TEST(CapabilityMap, KeysThatAreNoStringsAreSkipped) {
  Value v = Value::map(Type::of(Kind::Int32), Type::of(Kind::Dynamic), {{Value(1), Value::dynamic(Value(true))}});
  EXPECT_TRUE(capability_map_from_value(v).entries.empty());
  // Also when the whole map comes inside a dynamic (a reply with the dynamic-payload flag).
  Value d = Value::dynamic(capability_map_value(CapabilityMap{{{"a", Value(1)}}}));
  EXPECT_EQ(capability_map_from_value(d).find("a")->to_int(), 1);
}

// ---- metaObject --------------------------------------------------------------------------------

TEST(MetaObjects, RoundTripAndOverloadLookup) {
  const std::string b = encode_meta_object(sample_meta());
  MetaObject back = decode_meta_object(b);
  ASSERT_EQ(back.methods.size(), 3u);
  EXPECT_EQ(back.methods[0].description, "speaks");
  EXPECT_EQ(back.description, "a test object");
  EXPECT_EQ(back.signals.at(0).name, "serviceAdded");
  EXPECT_EQ(back.find("say", "(ss)").uid, 101u);
  EXPECT_EQ(back.find("say", "(s)<Annotated,text>").uid, 100u);  // annotations ignored
  EXPECT_EQ(back.find("getAngles").uid, 102u);
  EXPECT_THROW(back.find("say"), NotFoundError);  // ambiguous without a signature
  EXPECT_THROW(back.find("walk"), NotFoundError);
  EXPECT_EQ(encode_meta_object(back), b);
  EXPECT_EQ(meta_object_value(back).type().signature().front(), '(');
  EXPECT_TRUE(meta_object_type().same_shape(Type::parse(kMetaObjectSignature)));
}

TEST(MetaObjects, TruncatedOrHostileBytesAreRefused) {
  expect_every_prefix_refused(encode_meta_object(sample_meta()), [](std::string_view b) { return decode_meta_object(b); });
  EXPECT_THROW(decode_meta_object(kHugeCount), ProtocolError);
  // A method of 3 fields is no MetaMethod.
  Value short_method = Value::tuple({Value::map(Type::of(Kind::UInt32), Type::parse("(Iss)"),
                                                {{Value(1u), Value::tuple({Value(1u), Value("v"), Value("f")})}})});
  EXPECT_THROW(meta_object_from_value(short_method), ProtocolError);
  EXPECT_THROW(meta_object_from_value(Value(1)), ProtocolError);
}

// ---- ServiceInfo -------------------------------------------------------------------------------

TEST(ServiceInfos, RoundTripWithAndWithoutTheObjectUid) {
  for (bool with_uid : {true, false}) {
    const std::string b = encode_service_info(sample_service(), with_uid);
    ServiceInfo back = decode_service_info(b, with_uid);
    EXPECT_EQ(back.name, "ALMotion");
    EXPECT_EQ(back.service_id, 2u);
    EXPECT_EQ(back.process_id, 1234u);
    EXPECT_EQ(back.endpoints, sample_service().endpoints);
    EXPECT_EQ(back.object_uid, with_uid ? "uid" : "");
    EXPECT_EQ(encode_service_info(back, with_uid), b);
    EXPECT_EQ(service_info_value(back, with_uid).items().size(), with_uid ? 7u : 6u);
  }
  EXPECT_EQ(service_info_type(true).signature(), kServiceInfoSignature);
  EXPECT_EQ(service_info_type(false).signature(), kServiceInfoSignatureWithoutUid);
}

TEST(ServiceInfos, TruncatedMisshapenOrHostileBytesAreRefused) {
  const std::string b = encode_service_info(sample_service());
  expect_every_prefix_refused(b, [](std::string_view x) { return decode_service_info(x); });
  EXPECT_THROW(decode_service_info(b, /*with_object_uid=*/false), ProtocolError);  // 7 fields read as 6: trailing bytes
  // An endpoint list announcing 0xffffffff strings.
  std::string hostile = encode(Value("a"), Type::of(Kind::String)) + std::string(4, '\0') +
                        encode(Value("m"), Type::of(Kind::String)) + std::string(4, '\0') + kHugeCount;
  EXPECT_THROW(decode_service_info(hostile), ProtocolError);
  EXPECT_THROW(service_info_from_value(Value::tuple({Value("x")})), ProtocolError);
}

// ---- replies -----------------------------------------------------------------------------------

TEST(Replies, TheDynamicPayloadFlagOverridesTheDeclaredType) {
  Message r;
  r.header.type = MessageType::Reply;
  r.header.flags = kFlagDynamicPayload;
  r.body = encode(Value(std::int64_t{42}), Type::parse("m"));
  EXPECT_EQ(decode_reply(r, Type::parse("i")).to_int(), 42);  // declared i, sent as a dynamic l
  r.header.flags = 0;
  r.body.clear();
  EXPECT_TRUE(decode_reply(r, Type::parse("v")).is_void());
}

TEST(Replies, AReplyRepeatsItsCallsIdAndAddressWithoutFlags) {
  Message call;
  call.header.id = 9;
  call.header.type = MessageType::Call;
  call.header.flags = kFlagDynamicPayload;
  call.header.service = 2;
  call.header.object = 1;
  call.header.action = 180;
  call.body = "args";
  Message r = reply_to(call, MessageType::Error, encode_error_text("no such joint"));
  EXPECT_EQ(r.header.id, 9u);
  EXPECT_EQ(r.header.type, MessageType::Error);
  EXPECT_EQ(r.header.flags, 0);
  EXPECT_EQ(r.header.service, 2u);
  EXPECT_EQ(r.header.action, 180u);
  EXPECT_EQ(error_text(r), "no such joint");
  EXPECT_EQ(r.body, encode(Value("no such joint"), Type::parse("m")));  // a dynamic string, as libqi sends
}

TEST(Replies, AnErrorBodyThatDoesNotDecodeIsDescribed) {
  Message r;
  r.header.type = MessageType::Error;
  r.body = std::string("\x05\x00\x00\x00", 4);  // a signature of 5 bytes that are not there
  EXPECT_EQ(error_text(r), "(an error reply of 4 bytes that does not decode)");
}

// ---- ground truth ------------------------------------------------------------------------------

TEST(GroundTruths, RoundTripThroughTheWire) {
  anv1::GroundTruth g;
  g.cell = anv1::Cell::Right;
  g.u = 0.75;
  g.v = 0.5;
  g.bearing = -0.2;
  const std::string b = encode(ground_truth_value(g), Type::of(Kind::Dynamic));
  const anv1::GroundTruth back = ground_truth_from_value(decode(b, Type::of(Kind::Dynamic)));
  EXPECT_EQ(back.cell, anv1::Cell::Right);
  EXPECT_EQ(back.u, 0.75);
  EXPECT_EQ(back.v, 0.5);
  EXPECT_EQ(back.bearing, -0.2);
  // Any numeric widths (libqi's Python sends l and d).
  Value wide = Value::list(Type::of(Kind::Dynamic), {Value::dynamic(Value(std::int64_t{4})), Value::dynamic(Value(0.5f)),
                                                     Value::dynamic(Value(1)), Value::dynamic(Value(0.0))});
  EXPECT_EQ(ground_truth_from_value(wide).cell, anv1::Cell::Center);
}

TEST(GroundTruths, AWrongArityOrCellIsRefused) {
  expect_every_prefix_refused(encode(ground_truth_value(anv1::GroundTruth{}), Type::of(Kind::Dynamic)),
                              [](std::string_view b) { return ground_truth_from_value(decode(b, Type::of(Kind::Dynamic))); });
  Value three = Value::list(Type::of(Kind::Dynamic), {Value::dynamic(Value(1)), Value::dynamic(Value(0.5)),
                                                      Value::dynamic(Value(0.5))});
  try {
    ground_truth_from_value(three);
    FAIL();
  } catch (const ProtocolError& e) {
    EXPECT_STREQ(e.what(), "ANV1Simulation.groundTruth: expected 4 fields, got 3");
  }
  anv1::GroundTruth g;
  g.cell = static_cast<anv1::Cell>(anv1::kNumCells);
  EXPECT_THROW(ground_truth_from_value(ground_truth_value(g)), ProtocolError);
}

// ---- camera ------------------------------------------------------------------------------------

TEST(Camera, CodesAndSizes) {
  EXPECT_EQ(resolution_size(Resolution::QQQQVGA), std::make_pair(40, 30));
  EXPECT_EQ(resolution_size(Resolution::QQQVGA), std::make_pair(80, 60));
  EXPECT_EQ(resolution_size(Resolution::QQVGA), std::make_pair(160, 120));
  EXPECT_EQ(resolution_size(Resolution::QVGA), std::make_pair(320, 240));
  EXPECT_EQ(resolution_size(Resolution::VGA), std::make_pair(640, 480));
  EXPECT_THROW(resolution_size(static_cast<Resolution>(3)), std::invalid_argument);
  // The wire codes NAOqi documents.
  EXPECT_EQ(static_cast<int>(ColorSpace::Y), 0);
  EXPECT_EQ(static_cast<int>(ColorSpace::YUV422), 9);
  EXPECT_EQ(static_cast<int>(ColorSpace::RGB), 11);
  EXPECT_EQ(static_cast<int>(ColorSpace::BGR), 13);
  EXPECT_TRUE(is_known(ColorSpace::BGR));
  EXPECT_FALSE(is_known(static_cast<ColorSpace>(12)));
  EXPECT_FALSE(is_known(static_cast<Resolution>(-1)));
  const CameraSettings defaults;  // 320x240 RGB, as before the enums
  EXPECT_EQ(static_cast<int>(defaults.resolution), 1);
  EXPECT_EQ(static_cast<int>(defaults.color_space), 11);
}

TEST(Images, PackAndConvertRoundTrip) {
  anv1::Image rgb(8, 2, 3);
  for (std::size_t k = 0; k < rgb.data.size(); ++k) rgb.data[k] = static_cast<std::uint8_t>(k * 13);
  for (ColorSpace cs : {ColorSpace::RGB, ColorSpace::BGR}) {
    int layers = 0;
    std::string px = pack_image(rgb, cs, layers);
    Value al = Value::list(Type::of(Type::Kind::Dynamic),
                           {Value::dynamic(Value(std::int64_t{8})), Value::dynamic(Value(2.0)),  // any numeric width
                            Value::dynamic(Value(layers)), Value::dynamic(Value(static_cast<int>(cs))),
                            Value::dynamic(Value(0)), Value::dynamic(Value(0)), Value::dynamic(Value::raw(px))});
    EXPECT_EQ(image_from_alimage(al).data, rgb.data) << static_cast<int>(cs);
  }
  anv1::Image flat(4, 2, 3);
  for (std::size_t k = 0; k < flat.data.size(); k += 3) {
    flat.data[k] = 200;
    flat.data[k + 1] = 100;
    flat.data[k + 2] = 50;
  }
  int layers = 0;
  std::string yuv = pack_image(flat, ColorSpace::YUV422, layers);
  EXPECT_EQ(layers, 2);
  Value al = Value::tuple({Value(4), Value(2), Value(2), Value(9), Value(0), Value(0), Value::raw(yuv)});
  anv1::Image back = image_from_alimage(al);
  for (std::size_t k = 0; k < back.data.size(); ++k) EXPECT_NEAR(back.data[k], flat.data[k], 3);
  Value wrong = Value::tuple({Value(4), Value(2), Value(3), Value(11), Value(0), Value(0), Value::raw("short")});
  EXPECT_THROW(image_from_alimage(wrong), ProtocolError);
}

TEST(Images, TheImageArrayRoundTripsThroughTheWire) {
  anv1::Image rgb(6, 4, 3);
  for (std::size_t k = 0; k < rgb.data.size(); ++k) rgb.data[k] = static_cast<std::uint8_t>(k * 7 + 3);
  const ImageFov fov{0.5f, 0.4f, -0.5f, -0.4f};
  for (ColorSpace cs : {ColorSpace::RGB, ColorSpace::BGR, ColorSpace::YUV422, ColorSpace::Y}) {
    const Value al = alimage_value(rgb, cs, 1, 1234567890123, fov);
    const std::string b = encode(al, Type::of(Kind::Dynamic));  // as getImageRemote (declared m) sends it
    const Value got = decode(b, Type::of(Kind::Dynamic));
    ASSERT_EQ(got.items().size(), 12u);
    EXPECT_EQ(got.items()[0].to_int(), 6);
    EXPECT_EQ(got.items()[1].to_int(), 4);
    EXPECT_EQ(got.items()[3].to_int(), static_cast<int>(cs));
    EXPECT_EQ(got.items()[4].to_int(), 1234567);  // seconds
    EXPECT_EQ(got.items()[5].to_int(), 890123);   // microseconds
    EXPECT_EQ(got.items()[7].to_int(), 1);        // camera
    EXPECT_FLOAT_EQ(static_cast<float>(got.items()[8].to_double()), 0.5f);
    EXPECT_FLOAT_EQ(static_cast<float>(got.items()[11].to_double()), -0.4f);
    const anv1::Image back = image_from_alimage(got);
    ASSERT_EQ(back.width, 6);
    ASSERT_EQ(back.height, 4);
    if (cs == ColorSpace::RGB || cs == ColorSpace::BGR) {
      EXPECT_EQ(back.data, rgb.data);
    }
  }
}

TEST(Images, TruncatedOrMalformedArraysAreRefused) {
  anv1::Image rgb(2, 2, 3);
  const std::string b = encode(alimage_value(rgb, ColorSpace::RGB, 0, 0, ImageFov{}), Type::of(Kind::Dynamic));
  expect_every_prefix_refused(b, [](std::string_view x) { return image_from_alimage(decode(x, Type::of(Kind::Dynamic))); });
  std::vector<Value> six;
  for (int k = 0; k < 6; ++k) six.push_back(Value(2));
  EXPECT_THROW(image_from_alimage(Value::tuple(six)), ProtocolError);  // no pixels
  // A size beyond any camera is refused before anything is allocated for it.
  Value huge = Value::tuple({Value(100000), Value(100000), Value(3), Value(11), Value(0), Value(0), Value::raw("")});
  EXPECT_THROW(image_from_alimage(huge), ProtocolError);
  int layers = 0;
  EXPECT_THROW(pack_image(anv1::Image(3, 2, 3), ColorSpace::YUV422, layers), std::invalid_argument);  // odd width
  EXPECT_THROW(pack_image(rgb, static_cast<ColorSpace>(12), layers), std::invalid_argument);
  anv1::Image broken(2, 2, 3);
  broken.data.resize(5);
  EXPECT_THROW(pack_image(broken, ColorSpace::RGB, layers), anv1::ImageError);
}
