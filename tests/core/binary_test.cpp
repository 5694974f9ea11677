// Little-endian records: what the writer writes, the reader reads; lengths are never trusted.
#include <gtest/gtest.h>

#include "anv1/core/binary.hpp"

using namespace anv1;

TEST(BinaryRecords, RoundTripEveryFieldKind) {
  BinaryWriter w;
  w.u8(7);
  w.u32(0xdeadbeef);
  w.u64(1ULL << 40);
  w.i64(-5);
  w.f32(1.5f);
  w.f64(-2.25);
  w.str("abc");
  w.f64s({1.0, 2.0});
  BinaryReader r(w.bytes(), "blob");
  EXPECT_EQ(r.u8(), 7);
  EXPECT_EQ(r.u32(), 0xdeadbeefu);
  EXPECT_EQ(r.u64(), 1ULL << 40);
  EXPECT_EQ(r.i64(), -5);
  EXPECT_EQ(r.f32(), 1.5f);
  EXPECT_EQ(r.f64(), -2.25);
  EXPECT_EQ(r.str(), "abc");
  EXPECT_EQ(r.f64s(), (std::vector<double>{1.0, 2.0}));
  r.expect_end();
}

TEST(BinaryRecords, IntegersAreLittleEndian) {
  BinaryWriter w;
  w.u32(0x01020304);
  EXPECT_EQ(w.bytes(), std::string("\x04\x03\x02\x01", 4));
}

TEST(BinaryReader, HugeLengthFieldFailsWithoutAllocating) {
  BinaryWriter w;
  w.u64(~0ULL);  // a count of 2^64-1 floats
  BinaryReader r(w.bytes(), "blob");
  try {
    r.f32s();
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("blob: length 18446744073709551615 exceeds the file"), std::string::npos)
        << e.what();
  }
}

TEST(BinaryReader, TruncationAndTrailingBytesAreFormatErrors) {
  BinaryReader short_read(std::string(3, '\0'), "blob");
  EXPECT_THROW(short_read.u32(), FormatError);
  BinaryReader trailing(std::string(5, '\0'), "blob");
  trailing.u32();
  EXPECT_THROW(trailing.expect_end(), FormatError);
}
