// The one container: every way a file can be wrong is a FormatError that says which.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "anv1/core/container.hpp"
#include "support/temp_dir.hpp"

using namespace anv1;

namespace {

constexpr ContainerKind kKind{"ANV1TEST", 3, "test file"};

std::string error_of(const std::string& bytes, const ContainerKind& kind = kKind) {
  try {
    decode_container(kind, bytes, "f");
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Container, RoundTripsThePayload) {
  const std::string bytes = encode_container(kKind, "payload bytes");
  EXPECT_EQ(bytes.size(), kContainerHeaderBytes + 13 + kContainerChecksumBytes);
  EXPECT_EQ(bytes.substr(0, 8), "ANV1TEST");
  EXPECT_EQ(decode_container(kKind, bytes, "f"), "payload bytes");
  EXPECT_EQ(decode_container(kKind, encode_container(kKind, ""), "f"), "");
}

TEST(Container, AnotherKindIsNamed) {
  const ContainerKind other{"ANV1OTHR", 3, "other file"};
  EXPECT_EQ(error_of(encode_container(other, "x")), "f: not an anv1 test file");
}

TEST(Container, AnotherVersionIsNamedBeforeAnyChecksum) {
  const ContainerKind v2{"ANV1TEST", 2, "test file"};
  std::string old = encode_container(v2, "x");
  old.back() ^= 1;  // even a corrupted old file is reported by its version
  EXPECT_EQ(error_of(old).rfind("f: format version 2, this build of anv1 reads version 3", 0), 0u) << error_of(old);
}

TEST(Container, TruncatedPaddedAndCorruptedFilesSayWhich) {
  const std::string good = encode_container(kKind, "0123456789");
  EXPECT_NE(error_of(good.substr(0, 12)).find("truncated"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, good.size() - 1)).find("truncated or padded"), std::string::npos);
  EXPECT_NE(error_of(good + "x").find("truncated or padded"), std::string::npos);
  std::string flipped = good;
  flipped[kContainerHeaderBytes + 3] ^= 0x10;
  EXPECT_NE(error_of(flipped).find("checksum mismatch"), std::string::npos);
  std::string header = good;
  header[12] ^= 1;  // the payload size itself
  EXPECT_FALSE(error_of(header).empty());
}

TEST(Container, TheChecksumCoversTheHeaderNotOnlyThePayload) {
  // A file checksummed over its payload alone (the old checkpoint rule) is refused.
  const std::string good = encode_container(kKind, "abc");
  const std::string payload = good.substr(kContainerHeaderBytes, 3);
  BinaryWriter sum;
  sum.u64(fnv1a64(payload.data(), payload.size()));
  const std::string payload_only_sum = good.substr(0, kContainerHeaderBytes + 3) + sum.bytes();
  EXPECT_NE(error_of(payload_only_sum).find("checksum mismatch"), std::string::npos);
}

TEST(ContainerFile, ReadNamesTheFileAndItsKind) {
  anv1::test::TempDir t;
  write_container_file(t.path / "a.bin", kKind, "hello");
  EXPECT_EQ(read_container_file(t.path / "a.bin", kKind), "hello");
  try {
    read_container_file(t.path / "missing.bin", kKind);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("test file '" + (t.path / "missing.bin").string() + "': cannot open", 0), 0u)
        << e.what();
  }
}
