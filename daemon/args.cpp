#include "daemon/args.hpp"

#include <CLI/CLI.hpp>

#include "config/config.hpp"

namespace shadescan {

std::variant<DaemonArgs, int> parse_args(int argc, char** argv) {
  CLI::App app{
      "shadescand: builds a 3D model from each frame of a source (replay, watch folder, camera) "
      "and publishes it in a spool directory.\nSignals: SIGTERM/SIGINT stop after the frame in "
      "flight, SIGHUP reloads the configuration.\nExit status: 0 stopped or replay finished, 1 "
      "fatal error, 2 bad usage or configuration."};
  DaemonArgs args;
  args.config = default_config_path;
  std::string config = args.config.string();
  app.add_option("-c,--config", config, "configuration file (TOML)")->capture_default_str();
  app.add_flag("--check-config", args.check_config, "validate the configuration file and exit");
  app.add_option("--reload", args.reload_pid,
                 "send SIGHUP (reload the configuration) to the daemon with this PID and exit")
      ->check(CLI::PositiveNumber);
  app.set_version_flag("--version", std::string("shadescand ") + SHADESCAN_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  args.config = config;
  return args;
}

}  // namespace shadescan
