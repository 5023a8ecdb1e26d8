#pragma once
// The subcommands of `shadescan`. Each adds itself to the app; its callback throws
// shadescan::Error on failure, and main maps the error's kind to the exit code.

#include <CLI/CLI.hpp>

namespace shadescan::cli {

void add_reconstruct_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_devices_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_grab_command(CLI::App& app);

}  // namespace shadescan::cli
