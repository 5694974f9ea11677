#pragma once
/// \file How anv1::mpi spreads a generation: the balance, its settings, and the chunks it cuts (plain data
/// and pure functions, no MPI).

#include <string>
#include <utility>
#include <vector>

#include "anv1/core/validate.hpp"

namespace anv1::mpi {

/// How the chunks of a generation reach the ranks.
enum class Balance {
  Dynamic,  ///< chunks handed out as ranks return results, rank 0 evaluating chunks too; guided sizes
            ///< (each 1/(2 x ranks) of what is left, at least population / (32 x ranks)) unless chunk is set
  Static    ///< one contiguous block per rank, rank 0's included
};
/// "dynamic" | "static"; throws std::invalid_argument otherwise.
Balance parse_balance(const std::string& s);
const char* balance_name(Balance b);

/// Settings of the distributed evaluation.
struct MpiConfig {
  Balance balance = Balance::Dynamic;
  /// Individuals per chunk for Balance::Dynamic; 0 = guided sizes (see Balance::Dynamic).
  int chunk = 0;
  /// Balance::Dynamic: whether rank 0 evaluates chunks between its messages (else it only dispatches,
  /// unless it is the only rank). Static always gives rank 0 its block.
  bool rank0_evaluates = true;
  /// Chunks each worker rank holds at once (one computing, the rest queued so it never waits on rank 0).
  int depth = 2;
  /// Seconds rank 0 waits for any answer from a rank that holds work before it gives up.
  double stall_timeout_s = 600.0;

  void validate() const;
};

/// The chunks of a generation of `n` individuals over `ranks` ranks, as [begin, end) ranges in order:
/// Static: one block per rank (rank r gets chunk r; empty where n < ranks); Dynamic: guided or fixed sizes.
std::vector<std::pair<int, int>> plan_chunks(int n, int ranks, const MpiConfig& config);

}  // namespace anv1::mpi
