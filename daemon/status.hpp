#pragma once
// What the daemon reports about itself: <spool>/status.json and the systemd STATUS= line.

#include <chrono>
#include <cstdint>
#include <deque>
#include <nlohmann/json.hpp>
#include <string>

#include "capture/source.hpp"

namespace shadescan {

enum class DaemonState {
  starting,
  running,
  blocked,  // the spool refuses writes (full disk): the frame in hand is retried every second
  stopping,
  stopped,
  failed,  // the source failed beyond recovery; the daemon exits 1
};

const char* to_string(DaemonState state) noexcept;

struct DaemonStatus {
  DaemonState state = DaemonState::starting;
  std::chrono::system_clock::time_point started_at = std::chrono::system_clock::now();
  std::string source_kind;
  std::string source_state;
  std::uint64_t frames_captured = 0;
  std::uint64_t frames_published = 0;
  DropCounts frames_dropped;  // status.json: frames_dropped (total) and frames_dropped_by_reason
  std::uint64_t frames_failed = 0;
  std::uint64_t reconnects = 0;
  int workers = 0;           // pipeline threads
  int frames_in_flight = 0;  // taken from the source, not yet published
  double frame_seconds = 0;  // how long the oldest frame in flight has been running
  double fps = 0;            // frames finished (published or failed) per second, last 5 s
  std::string last_error;    // empty: null in JSON
};

nlohmann::json status_json(const DaemonStatus& status);

// "running: 12 published, 1 failed, 0 dropped, 9.8 fps"
std::string status_line(const DaemonStatus& status);

// Frames per second over a sliding window (or the time since start, while that is shorter).
class RateMeter {
 public:
  explicit RateMeter(std::chrono::steady_clock::time_point start) : start_(start) {}
  void tick(std::chrono::steady_clock::time_point now);
  double rate(std::chrono::steady_clock::time_point now);

 private:
  std::chrono::steady_clock::time_point start_;
  std::deque<std::chrono::steady_clock::time_point> ticks_;
};

}  // namespace shadescan
