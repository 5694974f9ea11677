#pragma once
/// \file summary.json's header, the same keys first in every command's summary, so that a script
/// reads any run folder alike:
///   command       "center", "flappy train", ...
///   command_line  the words the command was run with (arguments quoted for a shell where needed)
///   version       anv1's version
///   seeds         every seed the command ran (a list, also for one run)
///   population    individuals per generation
///   threads       evaluation threads (per rank under --mpi)
///   seconds       wall-clock seconds of this invocation (a resumed run: since it resumed)
///   mpi           null, or {ranks, balance, evaluations_per_rank, ...} under --mpi

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace anv1::cli {

/// main records the command line and the start time (before parsing).
void set_command_line(int argc, char** argv);
/// The recorded command line, e.g. "anv1 center --seed 2 --out 'my runs/c'".
const std::string& command_line();
/// Seconds since set_command_line.
double seconds_since_start();

/// The values only the command knows.
struct SummaryHeader {
  std::string command;
  std::vector<std::uint64_t> seeds;
  nlohmann::json population = nullptr;  ///< null for a command of several experiments (reproduce)
  int threads = 0;
  nlohmann::json mpi = nullptr;
};

/// The header's keys (see the file comment), to which a command adds its own.
nlohmann::json summary_header(const SummaryHeader& h);

/// `s` as one shell word: a path with spaces or quotes pastes back as it is.
std::string shell_quoted(const std::string& s);

}  // namespace anv1::cli
