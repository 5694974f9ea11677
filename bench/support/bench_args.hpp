#pragma once
// The benchmarks' command-line numbers. A value that is not a number in range is a UsageError, which
// each program prints as one line before exiting 2: std::stoi / std::stod would throw out of main (an
// abort) and atoi would read a flag such as --help as 0 and run on it.

#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace anv1::bench {

/// A bad command line; what() is the line to print (after the program's name).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// True when the command line asks for the usage (--help or -h anywhere).
inline bool wants_help(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) return true;
  return false;
}

/// `text` whole, as an integer in min..max; UsageError naming `what` otherwise.
inline int int_arg(const std::string& what, const std::string& text, int min, int max = INT_MAX) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  // strtol skips leading blanks and stops at the first non-digit: both would let "--help" or "8x" through.
  if (text.empty() || std::isspace(static_cast<unsigned char>(s[0])) || *end != '\0' || errno == ERANGE ||
      v < min || v > max)
    throw UsageError(what + " must be a whole number " +
                     (max == INT_MAX ? ">= " + std::to_string(min)
                                     : "in " + std::to_string(min) + ".." + std::to_string(max)) +
                     ", got '" + text + "'");
  return static_cast<int>(v);
}

/// `text` whole, as a finite number in min..max; UsageError naming `what` otherwise.
inline double number_arg(const std::string& what, const std::string& text, double min, double max) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (text.empty() || std::isspace(static_cast<unsigned char>(s[0])) || *end != '\0' || errno == ERANGE ||
      !std::isfinite(v) || v < min || v > max) {
    char range[64];
    std::snprintf(range, sizeof range, "%g..%g", min, max);
    throw UsageError(what + " must be a number in " + range + ", got '" + text + "'");
  }
  return v;
}

}  // namespace anv1::bench
