#pragma once
// Runs one subcommand of `shadescan` inside its module: the app holds only that subcommand, its
// callback throws shadescan::Error on failure, and the error's kind becomes the exit code.

#include <CLI/CLI.hpp>

namespace shadescan::cli {

// Documented in README.md; scripts depend on them.
int run_subcommand(int argc, char** argv, void (*add)(CLI::App&));

}  // namespace shadescan::cli
