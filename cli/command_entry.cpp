// The entry point of one subcommand's module, compiled once per module with
// SHADESCAN_ADD_COMMAND naming its add_*_command (cli/CMakeLists.txt).
#include "commands.hpp"
#include "run_subcommand.hpp"

extern "C" [[gnu::visibility("default")]] int shadescan_command_main(int argc, char** argv) {
  return shadescan::cli::run_subcommand(argc, argv, &shadescan::cli::SHADESCAN_ADD_COMMAND);
}
