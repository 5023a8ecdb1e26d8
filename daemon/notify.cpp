#include "daemon/notify.hpp"

#include <systemd/sd-daemon.h>

namespace shadescan {

Notifier::Notifier() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_ = std::chrono::microseconds(usec);
}

void Notifier::ready() { sd_notify(0, "READY=1"); }

void Notifier::reloading() { sd_notify(0, "RELOADING=1"); }

void Notifier::stopping() { sd_notify(0, "STOPPING=1"); }

void Notifier::status(const std::string& text) { sd_notify(0, ("STATUS=" + text).c_str()); }

void Notifier::watchdog_tick() {
  if (watchdog_.count() == 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ping_ < watchdog_ / 2) return;
  last_ping_ = now;
  sd_notify(0, "WATCHDOG=1");
}

}  // namespace shadescan
