#pragma once
// The command line of shadescand.

#include <filesystem>
#include <variant>

namespace shadescan {

struct DaemonArgs {
  std::filesystem::path config;
  bool check_config = false;  // validate the file and exit
  // --reload PID: sends SIGHUP to a running daemon and exits. The unit's ExecReload uses it
  // because a minimal system has no /bin/kill (procps).
  int reload_pid = 0;
};

// The arguments, or the exit code to end with now: 0 after --help/--version, 2 for bad usage.
std::variant<DaemonArgs, int> parse_args(int argc, char** argv);

}  // namespace shadescan
