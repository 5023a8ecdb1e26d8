#include "run_subcommand.hpp"

#include <iostream>

#include "base/error.hpp"

namespace shadescan::cli {
namespace {

int exit_code(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::usage:
    case ErrorKind::config:
      return 2;
    case ErrorKind::bad_input:
      return 3;
    case ErrorKind::no_object:
      return 4;
    case ErrorKind::io:
      return 5;
    case ErrorKind::device:
      return 6;
    case ErrorKind::internal:
      return 1;
  }
  return 1;
}

}  // namespace

int run_subcommand(int argc, char** argv, void (*add)(CLI::App&)) {
  CLI::App app{"shadescan: 3D models from single images (Sintunata & Aoki 2015)"};
  app.require_subcommand(1);
  add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 maps --help to exit 0 and every real parse error to a non-zero code; ours is 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const Error& e) {
    std::cerr << "shadescan: " << e.what() << '\n';
    return exit_code(e.kind());
  } catch (const std::exception& e) {
    std::cerr << "shadescan: internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace shadescan::cli
