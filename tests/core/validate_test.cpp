// The validation vocabulary: one message shape, parts a caller can reword.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "anv1/core/validate.hpp"

using namespace anv1;

namespace {

template <class F>
ConfigError error_of(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", "", "");
}

}  // namespace

TEST(RequireIn, IntegersNameTheFieldTheRangeAndTheValue) {
  const ConfigError e = error_of([] { require_in("Cfg.population", 1, 2, 100); });
  EXPECT_STREQ(e.what(), "Cfg.population must be in 2..100, got 1");
  EXPECT_EQ(e.field(), "Cfg.population");
  EXPECT_EQ(e.requirement(), "in 2..100");
  EXPECT_EQ(e.got(), "1");
  EXPECT_NO_THROW(require_in("x", 2, 2, 100));
  EXPECT_NO_THROW(require_in("x", 100, 2, 100));
}

TEST(RequireIn, FloatingPointRangesAreClosedAndRejectNan) {
  EXPECT_STREQ(error_of([] { require_in("Cfg.p", 1.5, 0.0, 1.0); }).what(), "Cfg.p must be in [0, 1], got 1.5");
  EXPECT_STREQ(error_of([] { require_in("Cfg.p", std::nan(""), 0.0, 1.0); }).what(), "Cfg.p must be in [0, 1], got nan");
  EXPECT_NO_THROW(require_in("Cfg.p", 1.0, 0.0, 1.0));
}

TEST(RequireAtLeast, FloatingPointMustAlsoBeFinite) {
  EXPECT_STREQ(error_of([] { require_at_least("m", std::numeric_limits<double>::infinity(), 0.0); }).what(),
               "m must be finite and >= 0, got inf");
  EXPECT_STREQ(error_of([] { require_at_least("n", -1, 0); }).what(), "n must be >= 0, got -1");
  EXPECT_STREQ(error_of([] { require_above("s", 0.0, 0.0); }).what(), "s must be finite and > 0, got 0");
  EXPECT_STREQ(error_of([] { require_open("f", 170.0, 1.0, 170.0); }).what(), "f must be in (1, 170), got 170");
}

TEST(FormatNumber, KeepsTenSignificantDigits) {
  EXPECT_EQ(format_number(2.0857), "2.0857");
  EXPECT_EQ(format_number(-0.671952), "-0.671952");
  EXPECT_EQ(format_number(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(format_number(100000), "100000");
}

TEST(ConfigError, IsAnInvalidArgument) {
  EXPECT_THROW(require(false, "a", "b", "c"), std::invalid_argument);
}
