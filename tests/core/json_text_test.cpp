#include "anv1/core/json_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

TEST(JsonNestingDepth, CountsArraysAndObjects) {
  EXPECT_EQ(anv1::json_nesting_depth("1"), 0u);
  EXPECT_EQ(anv1::json_nesting_depth("[]"), 1u);
  EXPECT_EQ(anv1::json_nesting_depth(R"({"a": [1, {"b": [2]}], "c": {}})"), 4u);
}

TEST(JsonNestingDepth, IgnoresBracketsInsideStrings) {
  EXPECT_EQ(anv1::json_nesting_depth(R"({"a": "[[[[{{{{"})"), 1u);
  // An escaped quote does not end the string, an escaped backslash before the quote does.
  EXPECT_EQ(anv1::json_nesting_depth(R"(["\"[[[", "\\", [[]]])"), 3u);
}

TEST(JsonNestingDepth, BoundsTextThatIsNotJson) {
  EXPECT_EQ(anv1::json_nesting_depth(std::string(100000, '[')), 100000u);
  EXPECT_EQ(anv1::json_nesting_depth("]]]["), 1u);
}

TEST(JsonDepthProblem, NamesTheDepthAndTheBound) {
  EXPECT_EQ(anv1::json_depth_problem(std::string(64, '[') + std::string(64, ']')), "");
  EXPECT_EQ(anv1::json_depth_problem(std::string(65, '[')), "nests arrays or objects 65 levels deep (at most 64)");
  EXPECT_EQ(anv1::json_depth_problem("[[[", 2), "nests arrays or objects 3 levels deep (at most 2)");
}

TEST(ClipForMessage, EscapesControlCharactersAndShortens) {
  EXPECT_EQ(anv1::clip_for_message(std::string("a\0b\n", 4)), "a\\x00b\\x0a");
  EXPECT_EQ(anv1::clip_for_message("short"), "short");
  const std::string clipped = anv1::clip_for_message(std::string(100000, 'x'), 10);
  EXPECT_EQ(clipped, std::string(10, 'x') + "... (100000 bytes)");
}

}  // namespace
