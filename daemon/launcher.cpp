// shadescand, the executable: blocks the stop and reload signals, then loads the daemon.
// The daemon needs some 55 shared libraries (OpenCV, libcamera, lttng, gnutls ...), and the
// dynamic loader maps and relocates them before a program's first instruction, tens of
// milliseconds in which a SIGTERM would kill it half started. This launcher needs only the C++
// runtime: the signals are blocked before anything else loads, and a SIGTERM that comes while
// the daemon starts waits for its signalfd (the mask survives into every thread).
#include <csignal>
#include <cstdio>

#include "base/module.hpp"

namespace {

// From .preinit_array: before the launcher's own library constructors even.
void block_daemon_signals(int, char**, char**) {
  sigset_t set;
  sigemptyset(&set);
  for (const int sig : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&set, sig);
  sigprocmask(SIG_BLOCK, &set, nullptr);
}

[[gnu::section(".preinit_array"),
  gnu::used]] void (*const block_signals_first)(int, char**, char**) = block_daemon_signals;

using Main = int (*)(int, char**);

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto daemon_main = reinterpret_cast<Main>(shadescan::module_symbol(
        shadescan::module_path("SHADESCAN_DAEMON_MODULE", SHADESCAN_BUILD_DIR,
                               SHADESCAN_DAEMON_MODULE_BUILD, "shadescand.so"),
        "shadescand_main"));
    return daemon_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "<3>shadescand: %s\n", e.what());
    return 1;
  }
}
