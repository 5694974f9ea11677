// Whole-file reads are bounded and never block; writes are atomic.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <string>

#include "anv1/core/files.hpp"
#include "support/temp_dir.hpp"

using namespace anv1;

namespace {

std::string reason_of(const std::filesystem::path& p, std::uint64_t max = kMaxFileBytes) {
  try {
    read_file(p, max);
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), "'" + p.string() + "': " + e.reason());
    return e.reason();
  }
  return "";
}

}  // namespace

TEST(ReadFile, ReadsWhatAtomicWriteWrote) {
  anv1::test::TempDir t;
  const std::string bytes("a\0b\xff", 4);
  atomic_write_file(t.path / "x", bytes);
  EXPECT_EQ(read_file(t.path / "x"), bytes);
  atomic_write_file(t.path / "x", "second");
  EXPECT_EQ(read_file(t.path / "x"), "second");
  // No temporary file is left beside the target.
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(t.path)) n += e.is_regular_file();
  EXPECT_EQ(n, 1);
}

TEST(ReadFile, RefusesAMissingFileAndAFolder) {
  anv1::test::TempDir t;
  EXPECT_EQ(reason_of(t.path / "missing").rfind("cannot open", 0), 0u);
  EXPECT_EQ(reason_of(t.path), "is a folder, not a file");
}

TEST(ReadFile, RefusesAFifoAtOnceInsteadOfBlocking) {
  anv1::test::TempDir t;
  const auto fifo = t.path / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(reason_of(fifo), "is not a regular file");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST(ReadFile, RefusesADeviceWithoutReadingIt) {
  // /dev/zero never ends: a read without a bound would fill memory.
  EXPECT_EQ(reason_of("/dev/zero"), "is not a regular file");
}

TEST(ReadFile, RefusesAFileAboveTheLimitBeforeAllocating) {
  anv1::test::TempDir t;
  atomic_write_file(t.path / "big", std::string(100, 'x'));
  EXPECT_EQ(reason_of(t.path / "big", 99), "is 100 bytes, more than the 99 accepted");
  EXPECT_EQ(read_file(t.path / "big", 100).size(), 100u);
}

TEST(AtomicWrite, IntoAMissingFolderThrowsAndLeavesNothing) {
  anv1::test::TempDir t;
  EXPECT_THROW(atomic_write_file(t.path / "no" / "x", "y"), std::system_error);
  EXPECT_FALSE(std::filesystem::exists(t.path / "no"));
}
