#pragma once
// SIGTERM, SIGINT and SIGHUP arrive through a signalfd and are handled in the main loop: no work
// happens in a signal handler, and a signal never interrupts a frame half-published.

#include <chrono>
#include <optional>

#include "base/owned_fd.hpp"

namespace shadescan {

class SignalFd {
 public:
  // Blocks the signals in the calling thread; construct it before any thread starts, so that
  // every thread inherits the mask and the signals are only ever read here.
  SignalFd();

  // The next pending signal, waiting at most `timeout` for one.
  std::optional<int> next(std::chrono::milliseconds timeout);

 private:
  OwnedFd fd_;
};

}  // namespace shadescan
