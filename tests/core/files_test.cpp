// Whole-file reads are bounded and never block; writes are atomic.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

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

namespace {
int open_descriptors() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
  return n;
}
std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}
}  // namespace

TEST(AtomicWrite, AFailedFsyncClosesTheDescriptorAndRemovesTheTemporary) {
  anv1::test::TempDir t;
  atomic_write_file(t.path / "f", "old");
  const int before = open_descriptors();
  detail::fsync_for_write = [](int) {
    errno = EIO;
    return -1;
  };
  for (int i = 0; i < 20; ++i) {
    try {
      atomic_write_file(t.path / "f", "new");
      ADD_FAILURE() << "a failed fsync was not reported";
    } catch (const std::system_error& e) {
      EXPECT_EQ(e.code().value(), EIO);
      EXPECT_NE(std::string(e.what()).find("cannot flush"), std::string::npos) << e.what();
    }
  }
  detail::fsync_for_write = ::fsync;
  EXPECT_EQ(open_descriptors(), before) << "descriptors leaked by the failed writes";
  EXPECT_EQ(names_in(t.path), std::vector<std::string>{"f"});  // no temporary left behind
  EXPECT_EQ(read_file(t.path / "f"), "old");
}

TEST(AtomicWrite, TemporaryNamesAreUniquePerCallAndCarryThePidAfterTmp) {
  const auto a = detail::temp_path_for("/x/run/summary.json").filename().string();
  const auto b = detail::temp_path_for("/x/run/summary.json").filename().string();
  const std::string prefix = ".summary.json.tmp." + std::to_string(::getpid()) + ".";
  ASSERT_EQ(a.rfind(prefix, 0), 0u) << a;
  ASSERT_EQ(b.rfind(prefix, 0), 0u) << b;
  EXPECT_NE(a, b);
  EXPECT_EQ(a.find_first_not_of("0123456789", prefix.size()), std::string::npos) << a;  // the counter
}

TEST(AtomicWrite, TwoThreadsWritingOneFileNeverCollideOnTheTemporary) {
  // With one temporary name per process the threads truncated and renamed each other's file.
  anv1::test::TempDir t;
  const std::string a(64 * 1024, 'a'), b(64 * 1024, 'b');
  std::atomic<int> errors{0};
  auto writer = [&](const std::string& content) {
    for (int i = 0; i < 200; ++i) {
      try {
        atomic_write_file(t.path / "f", content);
      } catch (const std::exception&) {
        ++errors;
      }
    }
  };
  std::thread t1(writer, std::cref(a)), t2(writer, std::cref(b));
  t1.join();
  t2.join();
  EXPECT_EQ(errors.load(), 0);
  const std::string got = read_file(t.path / "f");
  EXPECT_TRUE(got == a || got == b) << "a mixed or truncated file of " << got.size() << " bytes";
  EXPECT_EQ(names_in(t.path), std::vector<std::string>{"f"});
}

TEST(StaleTemporaries, ThePidIsReadFromTheNameTempPathForGives) {
  const std::string mine = detail::temp_path_for("dir/x.csv").filename().string();
  EXPECT_EQ(temporary_pid(mine), static_cast<long>(::getpid()));
  EXPECT_EQ(temporary_pid(".x.csv.tmp.123"), 123);
  for (const char* not_one : {"x.csv", ".x.csv", ".x.tmp.", ".x.tmp.12a", ".x.tmp.1.", ".x.tmp.1.b", "x.tmp.5"})
    EXPECT_EQ(temporary_pid(not_one), 0) << not_one;
}

TEST(StaleTemporaries, OnlyDeadWritersTemporariesAreRemoved) {
  anv1::test::TempDir t;
  // A pid above the kernel's limit (pid_max is at most 2^22) names no process.
  const std::string dead = ".a.csv.tmp.999999999.0", living = detail::temp_path_for(t.path / "b.csv").filename().string();
  for (const std::string& name : {dead, living, std::string("a.csv")}) atomic_write_file(t.path / name, "x");
  EXPECT_EQ(remove_stale_temporaries(t.path), 1);
  EXPECT_EQ(names_in(t.path), (std::vector<std::string>{living, "a.csv"}));
}
