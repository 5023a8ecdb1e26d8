// shadescan: the command-line front of the pipeline. No logic lives here that the libraries lack.

#include <CLI/CLI.hpp>
#include <iostream>

#include "base/error.hpp"
#include "commands.hpp"

namespace {

// Documented in README.md; scripts depend on them.
int exit_code(shadescan::ErrorKind kind) {
  switch (kind) {
    case shadescan::ErrorKind::usage:
      return 2;
    case shadescan::ErrorKind::config:
      return 2;
    case shadescan::ErrorKind::bad_input:
      return 3;
    case shadescan::ErrorKind::no_object:
      return 4;
    case shadescan::ErrorKind::io:
      return 5;
    case shadescan::ErrorKind::device:
      return 6;
    case shadescan::ErrorKind::internal:
      return 1;
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shadescan: 3D models from single images (Sintunata & Aoki 2015)"};
  app.require_subcommand(1);
  shadescan::cli::add_reconstruct_command(app);
  shadescan::cli::add_synth_command(app);
  shadescan::cli::add_devices_command(app);
  shadescan::cli::add_eval_command(app);
  shadescan::cli::add_render_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 maps --help to exit 0 and every real parse error to a non-zero code; ours is 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const shadescan::Error& e) {
    std::cerr << "shadescan: " << e.what() << '\n';
    return exit_code(e.kind());
  } catch (const std::exception& e) {
    std::cerr << "shadescan: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
