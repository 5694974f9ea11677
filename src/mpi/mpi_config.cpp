// The balance's names, MpiConfig's checks and plan_chunks: pure functions.
#include "anv1/mpi/mpi_config.hpp"

#include <algorithm>
#include <stdexcept>

namespace anv1::mpi {

Balance parse_balance(const std::string& s) {
  if (s == "dynamic") return Balance::Dynamic;
  if (s == "static") return Balance::Static;
  throw std::invalid_argument("balance must be dynamic or static, got '" + s + "'");
}
const char* balance_name(Balance b) { return b == Balance::Dynamic ? "dynamic" : "static"; }

void MpiConfig::validate() const {
  require_in("MpiConfig.chunk", chunk, 0, 1000000);
  require_in("MpiConfig.depth", depth, 1, 64);
  require_above("MpiConfig.stall_timeout_s", stall_timeout_s, 0.0);
}

std::vector<std::pair<int, int>> plan_chunks(int n, int ranks, const MpiConfig& config) {
  if (n < 0 || ranks < 1) throw std::invalid_argument("plan_chunks: n must be >= 0 and ranks >= 1");
  std::vector<std::pair<int, int>> chunks;
  if (config.balance == Balance::Static) {
    for (int r = 0; r < ranks; ++r)
      chunks.emplace_back(static_cast<int>(static_cast<long long>(n) * r / ranks),
                          static_cast<int>(static_cast<long long>(n) * (r + 1) / ranks));
  } else if (config.chunk > 0) {
    for (int b = 0; b < n; b += config.chunk) chunks.emplace_back(b, std::min(n, b + config.chunk));
  } else {
    // Guided: each chunk a share of what is left, so that the first are large (few messages) and the
    // last small (a rank still busy with one at the end leaves the others idle only briefly).
    const int smallest = std::max(1, n / (32 * ranks));
    for (int b = 0; b < n;) {
      const int size = std::max(smallest, (n - b + 2 * ranks - 1) / (2 * ranks));
      chunks.emplace_back(b, std::min(n, b + size));
      b += size;
    }
  }
  return chunks;
}

}  // namespace anv1::mpi
