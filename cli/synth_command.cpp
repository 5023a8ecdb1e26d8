// Placeholder until the command lands; keeps the CLI linkable.
#include "commands.hpp"

namespace shadescan::cli {

void add_synth_command(CLI::App& /*app*/) {}

}  // namespace shadescan::cli
