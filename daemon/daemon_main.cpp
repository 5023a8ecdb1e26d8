// shadescand's body, in the module the launcher (launcher.cpp) loads: arguments,
// configuration, spool, source, loop, exit code — in that order.
#include <cerrno>
#include <csignal>
#include <cstring>
#include <iostream>
#include <variant>

#include "base/error.hpp"
#include "base/frame_memory.hpp"
#include "config/config.hpp"
#include "daemon/args.hpp"
#include "daemon/log.hpp"
#include "daemon/loop.hpp"
#include "daemon/make_source.hpp"
#include "daemon/signals.hpp"

namespace {

// Documented in README-daemon.md: systemd's Restart=on-failure restarts on 1, not on 2.
int exit_code(const shadescan::Error& e) {
  return e.kind() == shadescan::ErrorKind::config || e.kind() == shadescan::ErrorKind::usage ? 2
                                                                                             : 1;
}

}  // namespace

extern "C" [[gnu::visibility("default")]] int shadescand_main(int argc, char** argv) {
  using namespace shadescan;
  keep_frame_memory();  // every frame reuses the last one's buffers instead of faulting them in
  const std::variant<DaemonArgs, int> parsed = parse_args(argc, argv);
  if (const int* code = std::get_if<int>(&parsed)) return *code;
  const DaemonArgs& args = std::get<DaemonArgs>(parsed);
  if (args.reload_pid > 0) {
    if (::kill(args.reload_pid, SIGHUP) == 0) return 0;
    const int err = errno;
    log(LogLevel::error,
        "shadescand: --reload " + std::to_string(args.reload_pid) + ": " + std::strerror(err));
    return 1;
  }
  try {
    // Before any thread exists, so that every thread inherits the blocked signals.
    SignalFd signals;
    Daemon daemon;
    daemon.config_path = args.config;
    daemon.config = load_config(args.config);
    if (args.check_config) {
      std::cout << args.config.string() << ": configuration OK\n";
      return 0;
    }
    daemon.spool = std::make_unique<Spool>(daemon.config.output.spool);
    daemon.source = make_source(daemon.config, *daemon.spool);
    return run_loop(std::move(daemon), signals);
  } catch (const Error& e) {
    log(LogLevel::error, std::string("shadescand: ") + e.what());
    return exit_code(e);
  } catch (const std::exception& e) {
    log(LogLevel::error, std::string("shadescand: internal error: ") + e.what());
    return 1;
  }
}
