// Placeholder: the 'reproduce' subcommand is registered here once its module lands.
#include "commands.hpp"

namespace anv1::cli {
void setup_reproduce(CLI::App&) {}
}  // namespace anv1::cli
