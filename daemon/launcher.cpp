// shadescand, the executable: blocks the stop and reload signals, then loads the daemon.
// The daemon needs some 55 shared libraries (OpenCV, libcamera, lttng, gnutls ...), and the
// dynamic loader maps and relocates them before a program's first instruction, tens of
// milliseconds in which a SIGTERM would kill it half started. This launcher needs only the C++
// runtime: the signals are blocked before anything else loads, and a SIGTERM that comes while
// the daemon starts waits for its signalfd (the mask survives into every thread).
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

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

// `--reload PID` (the unit's ExecReload) and `--version` need none of the daemon's libraries.
// The same options are in the daemon's own parser (args.cpp), for --help and for mixed use.
int answer_without_the_daemon(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::printf("shadescand %s\n", SHADESCAN_VERSION);
    return 0;
  }
  if (argc == 3 && std::strcmp(argv[1], "--reload") == 0) {
    char* end = nullptr;
    const long pid = std::strtol(argv[2], &end, 10);
    if (*argv[2] == '\0' || *end != '\0' || pid <= 0 || pid > INT_MAX) return -1;
    if (::kill(static_cast<pid_t>(pid), SIGHUP) == 0) return 0;
    std::fprintf(stderr, "<3>shadescand: --reload %ld: %s\n", pid, std::strerror(errno));
    return 1;
  }
  return -1;
}

int main(int argc, char** argv) {
  if (const int code = answer_without_the_daemon(argc, argv); code >= 0) return code;
  try {
    const auto daemon_main = reinterpret_cast<Main>(shadescan::module_symbol(
        shadescan::module_path("shadescand.so", SHADESCAN_BUILD_DIR, SHADESCAN_MODULE_BUILD_DIR),
        "shadescand_main"));
    return daemon_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "<3>shadescand: %s\n", e.what());
    return 1;
  }
}
