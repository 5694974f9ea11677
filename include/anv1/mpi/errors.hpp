#pragma once
/// \file The failures of anv1::mpi that cross ranks, one type per kind.

#include <stdexcept>
#include <string>

namespace anv1::mpi {

/// Thrown on a worker rank (by a RunFactory) to say the run refused its input (a setting, a file) rather
/// than failed while running: rank 0 then raises RankError with bad_input set.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failure on another rank, as rank 0 raises it: "rank R: <what the rank said>".
class RankError : public std::runtime_error {
 public:
  RankError(int rank, bool bad_input, const std::string& what)
      : std::runtime_error("rank " + std::to_string(rank) + ": " + what), rank_(rank), bad_input_(bad_input) {}
  /// The rank that failed.
  int rank() const { return rank_; }
  /// Whether it was a BadInput there (the CLI's exit 2), not a failure at run time.
  bool bad_input() const { return bad_input_; }

 private:
  int rank_;
  bool bad_input_;
};

}  // namespace anv1::mpi
