#include "daemon/metrics.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string_view>
#include <utility>

namespace shadescan {
namespace {

// Every value of the enums shown as one gauge per state: a state missing here would read 0
// whatever happens, so these lists follow the enums.
constexpr DaemonState daemon_states[] = {DaemonState::starting, DaemonState::running,
                                         DaemonState::blocked,  DaemonState::stopping,
                                         DaemonState::stopped,  DaemonState::failed};
constexpr SourceState source_states[] = {SourceState::opening, SourceState::streaming,
                                         SourceState::waiting, SourceState::disconnected,
                                         SourceState::finished};
// The kinds a frame fails with (README-daemon.md, the record's error_kind), shown from the start
// at 0 so that rate() sees the first failure; any other kind appears once counted.
constexpr ErrorKind frame_error_kinds[] = {ErrorKind::bad_input, ErrorKind::no_object,
                                           ErrorKind::usage, ErrorKind::internal};

// Shortest text that reads back as the same double, never in exponent form: "0.0005", "1",
// "1765432123.123456".
std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char text[400];  // the longest fixed form of a double
  const auto r = std::to_chars(text, text + sizeof text, v, std::chars_format::fixed);
  return std::string(text, r.ptr);
}

std::string number(std::uint64_t v) { return std::to_string(v); }

double unix_seconds(std::chrono::system_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

class Exposition {
 public:
  void family(std::string_view name, std::string_view type, std::string_view help) {
    text_ += "# HELP ";
    text_ += name;
    text_ += ' ';
    text_ += help;
    text_ += "\n# TYPE ";
    text_ += name;
    text_ += ' ';
    text_ += type;
    text_ += '\n';
  }

  // `labels` as pairs of name and value; values are escaped as the format asks.
  void sample(std::string_view name,
              std::initializer_list<std::pair<std::string_view, std::string_view>> labels,
              const std::string& value) {
    text_ += name;
    if (labels.size() > 0) {
      char sep = '{';
      for (const auto& [label, v] : labels) {
        text_ += sep;
        text_ += label;
        text_ += "=\"";
        for (const char c : v) {
          if (c == '\\' || c == '"') {
            text_ += '\\';
            text_ += c;
          } else if (c == '\n') {
            text_ += "\\n";
          } else {
            text_ += c;
          }
        }
        text_ += '"';
        sep = ',';
      }
      text_ += '}';
    }
    text_ += ' ';
    text_ += value;
    text_ += '\n';
  }

  void sample(std::string_view name, const std::string& value) { sample(name, {}, value); }

  // The cumulative buckets, _sum and _count of one histogram; `label` empty for none.
  void histogram(std::string_view name, std::string_view label, std::string_view value,
                 const Histogram& h) {
    const std::string bucket = std::string(name) + "_bucket";
    std::uint64_t cumulative = 0;
    for (std::size_t i = 0; i <= duration_buckets.size(); ++i) {
      cumulative += h.counts[i];
      const std::string le = i < duration_buckets.size() ? number(duration_buckets[i]) : "+Inf";
      if (label.empty()) {
        sample(bucket, {{"le", le}}, number(cumulative));
      } else {
        sample(bucket, {{label, value}, {"le", le}}, number(cumulative));
      }
    }
    const std::string sum = std::string(name) + "_sum", count = std::string(name) + "_count";
    if (label.empty()) {
      sample(sum, number(h.sum));
      sample(count, number(h.count));
    } else {
      sample(sum, {{label, value}}, number(h.sum));
      sample(count, {{label, value}}, number(h.count));
    }
  }

  std::string take() { return std::move(text_); }

 private:
  std::string text_;
};

}  // namespace

void Histogram::observe(double seconds) {
  if (!(seconds >= 0)) seconds = 0;  // a NaN must not poison the sum
  const auto bound = std::lower_bound(duration_buckets.begin(), duration_buckets.end(), seconds);
  ++counts[static_cast<std::size_t>(bound - duration_buckets.begin())];
  sum += seconds;
  ++count;
}

void DaemonMetrics::published(const std::vector<StageTiming>& timings,
                              std::chrono::system_clock::time_point now) {
  for (const StageTiming& t : timings) {
    auto it = std::find_if(stages.begin(), stages.end(),
                           [&](const StageHistogram& s) { return s.stage == t.stage; });
    if (it == stages.end()) {
      if (stages.size() == max_stages) continue;
      stages.push_back({t.stage, {}});
      it = stages.end() - 1;
    }
    it->seconds.observe(t.ms / 1000);
  }
  last_success = unix_seconds(now);
}

std::string metrics_text(const DaemonStatus& s, const DaemonMetrics& m) {
  Exposition e;
  e.family("shadescan_build_info", "gauge", "The version of shadescand; always 1.");
  e.sample("shadescan_build_info", {{"version", SHADESCAN_VERSION}}, "1");
  e.family("shadescan_start_time_seconds", "gauge", "When the daemon started, Unix time.");
  e.sample("shadescan_start_time_seconds", number(unix_seconds(s.started_at)));

  e.family("shadescan_state", "gauge",
           "The daemon's state, as in status.json: 1 for the current one, 0 for the others.");
  for (const DaemonState state : daemon_states)
    e.sample("shadescan_state", {{"state", to_string(state)}}, s.state == state ? "1" : "0");
  e.family("shadescan_source_info", "gauge", "The configured source kind; always 1.");
  e.sample("shadescan_source_info", {{"kind", s.source_kind}}, "1");
  e.family("shadescan_source_state", "gauge",
           "The frame source's state: 1 for the current one, 0 for the others.");
  for (const SourceState state : source_states)
    e.sample("shadescan_source_state", {{"state", to_string(state)}},
             s.source_state == to_string(state) ? "1" : "0");

  e.family("shadescan_frames_captured_total", "counter",
           "Frames the source delivered, those it dropped included.");
  e.sample("shadescan_frames_captured_total", number(s.frames_captured));
  e.family("shadescan_frames_published_total", "counter", "Models published in out/.");
  e.sample("shadescan_frames_published_total", number(s.frames_published));
  e.family("shadescan_frames_failed_total", "counter",
           "Failure records written, by the record's error_kind.");
  for (const ErrorKind kind : frame_error_kinds) {
    const auto it = m.failed.find(kind);
    e.sample("shadescan_frames_failed_total", {{"error_kind", to_string(kind)}},
             number(it == m.failed.end() ? std::uint64_t{0} : it->second));
  }
  for (const auto& [kind, n] : m.failed) {
    if (std::find(std::begin(frame_error_kinds), std::end(frame_error_kinds), kind) ==
        std::end(frame_error_kinds))
      e.sample("shadescan_frames_failed_total", {{"error_kind", to_string(kind)}}, number(n));
  }
  e.family("shadescan_frames_dropped_total", "counter",
           "Frames a live source lost: superseded by a newer one before the pipeline took it, "
           "or damaged.");
  e.sample("shadescan_frames_dropped_total", {{"reason", "superseded"}},
           number(s.frames_dropped.superseded));
  e.sample("shadescan_frames_dropped_total", {{"reason", "damaged"}},
           number(s.frames_dropped.damaged));
  e.family("shadescan_reconnects_total", "counter", "Camera reopenings after a loss.");
  e.sample("shadescan_reconnects_total", number(s.reconnects));
  e.family("shadescan_last_success_timestamp_seconds", "gauge",
           "When the latest model was published, Unix time; 0 before the first of this run.");
  e.sample("shadescan_last_success_timestamp_seconds", number(m.last_success));

  e.family("shadescan_workers", "gauge", "Pipeline threads.");
  e.sample("shadescan_workers", number(static_cast<std::uint64_t>(std::max(0, s.workers))));
  e.family("shadescan_frames_in_flight", "gauge",
           "Frames taken from the source and not yet published.");
  e.sample("shadescan_frames_in_flight",
           number(static_cast<std::uint64_t>(std::max(0, s.frames_in_flight))));
  e.family("shadescan_oldest_frame_in_flight_seconds", "gauge",
           "How long the oldest frame in flight has been in the pipeline; 0 when none is.");
  e.sample("shadescan_oldest_frame_in_flight_seconds", number(s.frame_seconds));

  e.family("shadescan_frame_duration_seconds", "histogram",
           "Time from taking a frame from the source to publishing its record: decoding, the "
           "pipeline, writing the files and waiting for the frames taken before it.");
  e.histogram("shadescan_frame_duration_seconds", "", "", m.frame);
  e.family("shadescan_stage_duration_seconds", "histogram",
           "Time of one pipeline stage on one frame whose model was published, as in the "
           "record's timings_ms.");
  for (const StageHistogram& stage : m.stages)
    e.histogram("shadescan_stage_duration_seconds", "stage", stage.stage, stage.seconds);
  return e.take();
}

}  // namespace shadescan
