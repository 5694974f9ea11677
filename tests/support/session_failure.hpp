#pragma once
// How the fault suites check a NAOqi session that must fail: with exception type E, in one line, and
// in bounded time. The type already tells an error from a wait that timed out; the clock bounds what is
// left to show: the options' timeouts were used, not the defaults (a session that ignored them, or
// hung, would take at least the default call timeout), and a timeout took at least its own length.
// Both hold on a loaded machine, unlike a tight bound.

#include <gtest/gtest.h>

#include <chrono>
#include <exception>
#include <string>

#include "anv1/nao/session.hpp"
#include "anv1/nao/session_options.hpp"

namespace anv1::test {

/// Opens a Session to `url` with `options`, which must throw E; returns its message.
template <typename E>
std::string session_failure(const std::string& url, const nao::SessionOptions& options,
                            std::chrono::milliseconds at_least = std::chrono::milliseconds(0)) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string what;
  try {
    nao::Session s(url, options);
    ADD_FAILURE() << "no exception";
  } catch (const E& e) {
    what = e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(took, nao::SessionOptions{}.call_timeout);
  EXPECT_GE(took, at_least);
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  return what;
}

}  // namespace anv1::test
