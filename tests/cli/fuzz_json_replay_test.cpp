// The JSON readers' fuzz entry point, exercised with any compiler: random bytes, and byte-level
// mutations of valid files (the shipped model card, the default schedule, a config.json) and of
// deeply nested ones. A crash, an exception other than the readers' bad-input errors or (in the ASan
// build) a memory error fails.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "anv1/core/files.hpp"
#include "anv1/core/rng.hpp"
#include "fuzz_json_entry.hpp"
#include "lifelong_schedule.hpp"

namespace {

int feed(const std::string& s) {
  return anv1::cli::fuzz_json(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

std::vector<std::string> valid_files() {
  return {anv1::read_file(std::string(ANV1_SOURCE_DIR) + "/models/locnet.json"),
          anv1::cli::schedule_json(anv1::cli::default_schedule()).dump(2),
          R"({"command": "flappy train", "version": "0.2.0", "seed": 1, "pop": 50, "algo": "anv1", "policy": "feedforward"})"};
}

}  // namespace

TEST(FuzzJsonReplay, RandomBytesNeverCrashTheReaders) {
  anv1::Rng rng(2026);
  const std::string alphabet = "{}[]\":,0123456789.-eE truefalsn\\u";
  std::string buf;
  for (int k = 0; k < 2000; ++k) {
    buf.resize(rng.next() % 300);
    // Half raw bytes, half JSON's own characters (which reach the readers past the parser).
    for (char& c : buf) c = k % 2 ? static_cast<char>(rng.next()) : alphabet[rng.next() % alphabet.size()];
    EXPECT_EQ(feed(buf), 0);
  }
}

TEST(FuzzJsonReplay, MutatedValidFilesNeverCrashTheReaders) {
  anv1::Rng rng(22);
  for (const std::string& file : valid_files()) {
    EXPECT_EQ(feed(file), 0);
    for (int k = 0; k < 400; ++k) {
      std::string m = file;
      for (int e = 0, edits = 1 + static_cast<int>(rng.next() % 4); e < edits; ++e) {
        const std::size_t at = rng.next() % m.size();
        switch (rng.next() % 3) {
          case 0: m[at] = static_cast<char>(rng.next()); break;
          case 1: m.erase(at, 1 + rng.next() % 8); break;
          default: m.insert(at, std::string(1 + rng.next() % 3, "[{\"0"[rng.next() % 4])); break;
        }
        if (m.empty()) m = "{";
      }
      EXPECT_EQ(feed(m), 0);
    }
  }
}

TEST(FuzzJsonReplay, NestingAtAndPastTheBoundNeverCrashesTheReaders) {
  for (std::size_t depth : {63, 64, 65, 5000, 200000}) {
    EXPECT_EQ(feed(std::string(depth, '[') + std::string(depth, ']')), 0);
    EXPECT_EQ(feed(R"({"phases": )" + std::string(depth, '[') + std::string(depth, ']') + "}"), 0);
    std::string objects;
    for (std::size_t k = 0; k < depth; ++k) objects += R"({"a":)";
    EXPECT_EQ(feed(objects + "1" + std::string(depth, '}')), 0);
  }
}
