#pragma once
// The daemon's Prometheus metrics (output.metrics, default <spool>/metrics.prom): the text
// format node_exporter's textfile collector reads, written whenever status.json is. The loop
// counts into these plain structs; metrics_text renders them with the status, and every metric
// is documented in README-daemon.md ("Metrics").

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "daemon/status.hpp"
#include "pipeline/reconstruct.hpp"

namespace shadescan {

// Upper bounds in seconds, shared by every duration histogram. A VGA frame's budget is 5 ms and
// its stages take 0.01-5 ms; a 1080p color-sfs frame takes 60 ms, a frame at max_pixels
// seconds. An observation equal to a bound counts in that bucket (Prometheus' "le").
inline constexpr std::array<double, 14> duration_buckets = {
    0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10};

// Fixed size: a daemon that runs for months holds the same few hundred bytes per histogram.
struct Histogram {
  std::array<std::uint64_t, duration_buckets.size() + 1> counts{};  // per bucket, last +Inf
  double sum = 0;
  std::uint64_t count = 0;
  void observe(double seconds);
};

struct StageHistogram {
  std::string stage;
  Histogram seconds;
};

// What status.json does not keep: per-stage and per-frame times, failures by kind, the time of
// the last model.
struct DaemonMetrics {
  // The pipeline has ten stages in all modes together; more names than this are not counted, so
  // that nothing a frame carries can grow the daemon's memory.
  static constexpr std::size_t max_stages = 32;

  Histogram frame;                     // taken from the source until its record is published
  std::vector<StageHistogram> stages;  // in the order first seen
  std::map<ErrorKind, std::uint64_t> failed;
  double last_success = 0;  // Unix time of the latest model published; 0 = none yet

  // A model published: its stages' times (StageTiming::ms) and the time it was published.
  void published(const std::vector<StageTiming>& timings,
                 std::chrono::system_clock::time_point now);
};

// The whole file: # HELP and # TYPE for every family, then its samples; no timestamps (the
// textfile collector refuses them).
std::string metrics_text(const DaemonStatus& status, const DaemonMetrics& metrics);

}  // namespace shadescan
