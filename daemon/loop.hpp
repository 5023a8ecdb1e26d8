#pragma once
// The daemon's main loop: frames from the capture thread through the pipeline into the spool,
// signals and reloads in between, status at least once a second.

#include <filesystem>
#include <memory>

#include "capture/source.hpp"
#include "config/config.hpp"
#include "daemon/signals.hpp"
#include "daemon/spool.hpp"

namespace shadescan {

struct Daemon {
  std::filesystem::path config_path;  // read again on SIGHUP
  Config config;
  std::unique_ptr<Spool> spool;
  std::unique_ptr<Source> source;
};

// Returns the exit code: 0 after SIGTERM/SIGINT or the end of a replay, 1 when the source fails
// beyond recovery.
int run_loop(Daemon daemon, SignalFd& signals);

}  // namespace shadescan
