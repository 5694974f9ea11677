#pragma once
// A scratch folder for one test: named after the test and the process (ctest runs tests as parallel
// processes), created empty, removed on destruction.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace anv1::test {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix = "anv1-test") {
    path = std::filesystem::temp_directory_path() /
           (prefix + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "-" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace anv1::test
