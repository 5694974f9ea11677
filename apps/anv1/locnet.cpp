// Placeholder: the 'locnet' subcommand is registered here once its module lands.
#include "commands.hpp"

namespace anv1::cli {
void setup_locnet(CLI::App&) {}
}  // namespace anv1::cli
