#include "daemon/signals.hpp"

#include <poll.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>

#include "base/error.hpp"

namespace shadescan {

SignalFd::SignalFd() {
  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGTERM);
  sigaddset(&mask, SIGINT);
  sigaddset(&mask, SIGHUP);
  if (pthread_sigmask(SIG_BLOCK, &mask, nullptr) != 0)
    throw Error(ErrorKind::io, "cannot block signals");
  // A consumer closing a pipe must not kill the daemon; write errors are handled where they occur.
  std::signal(SIGPIPE, SIG_IGN);
  fd_ = OwnedFd(::signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC));
  if (!fd_) throw Error(ErrorKind::io, std::string("signalfd: ") + std::strerror(errno));
}

std::optional<int> SignalFd::next(std::chrono::milliseconds timeout) {
  signalfd_siginfo info{};
  if (::read(fd_.get(), &info, sizeof info) == sizeof info) return static_cast<int>(info.ssi_signo);
  if (timeout.count() <= 0) return std::nullopt;
  pollfd pfd{fd_.get(), POLLIN, 0};
  if (::poll(&pfd, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
  if (::read(fd_.get(), &info, sizeof info) == sizeof info) return static_cast<int>(info.ssi_signo);
  return std::nullopt;
}

}  // namespace shadescan
