#pragma once
// The systemd service protocol (sd_notify(3)): READY, STATUS, STOPPING, RELOADING and watchdog
// pings. Every call is a no-op when the daemon does not run under systemd.

#include <chrono>
#include <string>

namespace shadescan {

class Notifier {
 public:
  Notifier();  // reads WATCHDOG_USEC once

  void ready();
  void reloading();
  void stopping();
  void status(const std::string& text);
  // Pings at half the watchdog interval; call it from the loop that must stay alive.
  void watchdog_tick();

 private:
  std::chrono::microseconds watchdog_{0};
  std::chrono::steady_clock::time_point last_ping_{};
};

}  // namespace shadescan
