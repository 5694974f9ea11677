// Placeholder: the 'center' subcommand is registered here once its module lands.
#include "commands.hpp"

namespace anv1::cli {
void setup_center(CLI::App&) {}
}  // namespace anv1::cli
