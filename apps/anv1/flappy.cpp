// Placeholder: the 'flappy' subcommand is registered here once its module lands.
#include "commands.hpp"

namespace anv1::cli {
void setup_flappy(CLI::App&) {}
}  // namespace anv1::cli
