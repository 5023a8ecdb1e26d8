#include "daemon/status.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "daemon/frame_id.hpp"

namespace shadescan {
namespace {

constexpr auto rate_window = std::chrono::seconds(5);

}  // namespace

const char* to_string(DaemonState state) noexcept {
  switch (state) {
    case DaemonState::starting:
      return "starting";
    case DaemonState::running:
      return "running";
    case DaemonState::blocked:
      return "blocked";
    case DaemonState::stopping:
      return "stopping";
    case DaemonState::stopped:
      return "stopped";
    case DaemonState::failed:
      return "failed";
  }
  return "unknown";
}

nlohmann::json status_json(const DaemonStatus& s) {
  return {
      {"state", to_string(s.state)},
      {"started_at", rfc3339(s.started_at)},
      {"updated_at", rfc3339(std::chrono::system_clock::now())},
      {"source_kind", s.source_kind},
      {"source_state", s.source_state},
      {"frames_captured", s.frames_captured},
      {"frames_published", s.frames_published},
      {"frames_dropped", s.frames_dropped.total()},
      {"frames_dropped_by_reason",
       {{"superseded", s.frames_dropped.superseded}, {"damaged", s.frames_dropped.damaged}}},
      {"frames_failed", s.frames_failed},
      {"workers", s.workers},
      {"frames_in_flight", s.frames_in_flight},
      {"oldest_frame_seconds", std::round(s.frame_seconds * 10) / 10},
      {"reconnects", s.reconnects},
      {"fps", std::round(s.fps * 100) / 100},
      {"last_error", s.last_error.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.last_error)},
  };
}

std::string status_line(const DaemonStatus& s) {
  char text[256];
  std::snprintf(text, sizeof text, "%s: %llu published, %llu failed, %llu dropped, %.1f fps",
                to_string(s.state), static_cast<unsigned long long>(s.frames_published),
                static_cast<unsigned long long>(s.frames_failed),
                static_cast<unsigned long long>(s.frames_dropped.total()), s.fps);
  return text;
}

void RateMeter::tick(std::chrono::steady_clock::time_point now) { ticks_.push_back(now); }

double RateMeter::rate(std::chrono::steady_clock::time_point now) {
  while (!ticks_.empty() && now - ticks_.front() > rate_window) ticks_.pop_front();
  // At least a second, so that the first frame does not read as a thousand per second.
  const auto span = std::clamp<std::chrono::steady_clock::duration>(
      now - start_, std::chrono::seconds(1), rate_window);
  return static_cast<double>(ticks_.size()) / std::chrono::duration<double>(span).count();
}

}  // namespace shadescan
