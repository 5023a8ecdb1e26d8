#include "daemon/loop.hpp"

#include <csignal>
#include <optional>

#include "base/error.hpp"
#include "daemon/frame_id.hpp"
#include "daemon/frame_result.hpp"
#include "daemon/log.hpp"
#include "daemon/make_source.hpp"
#include "daemon/notify.hpp"
#include "daemon/status.hpp"

namespace shadescan {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr auto report_period = std::chrono::milliseconds(500);  // "at least once a second"
constexpr auto retry_period = std::chrono::seconds(1);  // a full disk is polled, not watched
constexpr milliseconds tick{100};  // longest wait before signals are looked at again

// A frame whose result is computed but not yet in the spool (the disk may be full).
struct Pending {
  Frame frame;
  FrameResult result;
  Clock::time_point next_try{};
};

// The counters of the sources a reload replaced, so that status.json counts from the start.
struct RetiredSources {
  std::uint64_t captured = 0;
  std::uint64_t reconnects = 0;
  DropCounts dropped;
  void retire(const SourceStatus& s) {
    captured += s.captured;
    reconnects += s.reconnects;
    dropped += s.dropped;
  }
};

class Loop {
 public:
  Loop(Daemon daemon, SignalFd& signals) : d_(std::move(daemon)), signals_(signals) {
    status_.source_kind = to_string(d_.config.source.kind);
  }

  int run() {
    status_.state = DaemonState::running;
    log(LogLevel::notice,
        "shadescand: " + status_.source_kind + " source, spool " + d_.spool->root().string());
    notifier_.ready();
    report(true);
    bool finished = false;
    while (!stopping_) {
      handle_signals(milliseconds(0));
      if (stopping_) break;
      report(false);
      notifier_.watchdog_tick();
      if (pending_) {
        if (Clock::now() >= pending_->next_try) {
          deliver();
        } else {
          handle_signals(tick);
        }
        continue;
      }
      if (d_.source->status().state == SourceState::finished) {
        finished = true;
        break;
      }
      // max_fps: the next frame is taken no earlier than this. A live source meanwhile keeps
      // only its newest frame, counting the others as superseded; a file-backed one waits.
      if (const Clock::time_point now = Clock::now(); now < next_allowed_) {
        handle_signals(std::min(
            tick, std::chrono::duration_cast<milliseconds>(next_allowed_ - now) + milliseconds(1)));
        continue;
      }
      std::optional<Frame> frame;
      try {
        frame = d_.source->next(tick);
      } catch (const std::exception& e) {
        return fatal(std::string("source: ") + e.what());
      }
      if (!frame) continue;
      if (d_.config.source.max_fps > 0)
        next_allowed_ =
            Clock::now() + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(1.0 / d_.config.source.max_fps));
      process(std::move(*frame));
    }
    status_.state = DaemonState::stopping;
    notifier_.stopping();
    report(true);
    if (pending_) d_.source->acknowledge(pending_->frame, FrameOutcome::released);
    status_.state = DaemonState::stopped;
    report(true);
    log(LogLevel::notice, finished ? "shadescand: replay finished" : "shadescand: stopped");
    return 0;
  }

 private:
  int fatal(const std::string& why) {
    log(LogLevel::error, "shadescand: " + why);
    status_.state = DaemonState::failed;
    status_.last_error = why;
    report(true);
    return 1;
  }

  void handle_signals(milliseconds wait) {
    while (std::optional<int> sig = signals_.next(wait)) {
      wait = milliseconds(0);
      if (*sig == SIGHUP) {
        reload();
      } else {
        log(LogLevel::notice, std::string("shadescand: ") +
                                  (*sig == SIGINT ? "SIGINT" : "SIGTERM") +
                                  ", stopping after the frame in flight");
        stopping_ = true;
      }
    }
  }

  void reload() {
    notifier_.reloading();
    Config next;
    try {
      next = load_config(d_.config_path);
    } catch (const Error& e) {
      log(LogLevel::error,
          std::string("reload: ") + e.what() + "; keeping the running configuration");
      status_.last_error = std::string("reload: ") + e.what();
      notifier_.ready();
      return;
    }
    const bool new_spool = next.output.spool != d_.config.output.spool;
    if (new_spool || !same_source(next.source, d_.config.source) ||
        inbox_path(next) != inbox_path(d_.config) ||
        next.pipeline.max_pixels != d_.config.pipeline.max_pixels) {
      if (!reopen(next, new_spool)) {
        notifier_.ready();
        return;
      }
    }
    d_.config = std::move(next);
    status_.source_kind = to_string(d_.config.source.kind);
    log(LogLevel::notice, "reload: configuration " + d_.config_path.string() + " applied");
    notifier_.ready();
  }

  // Replaces spool and source for a reload; false (and the old ones kept) when the new fail.
  bool reopen(const Config& next, bool new_spool) {
    std::unique_ptr<Spool> spool;
    if (new_spool) {
      try {
        spool = std::make_unique<Spool>(next.output.spool);
      } catch (const Error& e) {
        log(LogLevel::error,
            std::string("reload: ") + e.what() + "; keeping the running configuration");
        return false;
      }
    }
    // The old source must let go of its inputs before the new one scans for them.
    if (pending_) d_.source->acknowledge(pending_->frame, FrameOutcome::released);
    pending_.reset();
    retired_.retire(d_.source->status());
    d_.source.reset();
    try {
      d_.source = make_source(next, spool ? *spool : *d_.spool);
    } catch (const Error& e) {
      log(LogLevel::error,
          std::string("reload: ") + e.what() + "; keeping the running configuration");
      d_.source = make_source(d_.config, *d_.spool);
      return false;
    }
    if (spool) d_.spool = std::move(spool);
    return true;
  }

  void process(Frame frame) {
    d_.source->begin_processing(frame);
    const std::string id = frame_id(frame);
    pending_ = Pending{.frame = {}, .result = process_frame(frame, d_.config.pipeline, id)};
    pending_->frame = std::move(frame);
    deliver();
  }

  // Puts the pending result into the spool, or keeps it for a retry when the spool refuses.
  void deliver() {
    Pending& p = *pending_;
    const FrameResult& r = p.result;
    const bool quarantine = !r.ok() && d_.source->quarantines_failures();
    try {
      if (quarantine) {
        d_.spool->write_failure(p.frame.origin, r);
      } else {
        d_.spool->publish(r, d_.config.output.formats, p.frame.bgr);
      }
      d_.spool->retain(d_.config.output.keep);
    } catch (const Error& e) {
      const std::string why = "cannot publish " + r.id + " (" + p.frame.origin + "): " + e.what();
      if (status_.state != DaemonState::blocked || status_.last_error != why)
        log(LogLevel::error, why + "; input kept, retrying every second");
      status_.state = DaemonState::blocked;
      status_.last_error = why;
      p.next_try = Clock::now() + retry_period;
      report(true);
      return;
    }
    if (status_.state == DaemonState::blocked) {
      log(LogLevel::notice, "spool writable again, publishing resumed");
      status_.state = DaemonState::running;
    }
    if (r.ok()) {
      ++status_.frames_published;
      log(LogLevel::info, "published " + r.id + " (" + p.frame.origin +
                              "): " + std::to_string(r.vertices) + " vertices, " +
                              std::to_string(r.faces) + " faces");
      d_.source->acknowledge(p.frame, FrameOutcome::published);
    } else {
      ++status_.frames_failed;
      log(LogLevel::warning, "failed " + r.id + " (" + p.frame.origin + "): " + r.error);
      status_.last_error = p.frame.origin + ": " + r.error;
      d_.source->acknowledge(p.frame, FrameOutcome::failed);
    }
    meter_.tick(Clock::now());
    pending_.reset();
  }

  void report(bool force) {
    const Clock::time_point now = Clock::now();
    if (!force && now - last_report_ < report_period) return;
    last_report_ = now;
    const SourceStatus source = d_.source ? d_.source->status() : SourceStatus{};
    status_.source_state = to_string(source.state);
    status_.frames_captured = retired_.captured + source.captured;
    status_.frames_dropped = retired_.dropped;
    status_.frames_dropped += source.dropped;
    status_.reconnects = retired_.reconnects + source.reconnects;
    status_.fps = meter_.rate(now);
    if (!source.last_error.empty() && source.last_error != last_source_error_) {
      last_source_error_ = source.last_error;
      status_.last_error = "source: " + source.last_error;
      log(LogLevel::warning, status_.last_error);
    }
    try {
      d_.spool->write_status(status_json(status_));
      status_write_error_.clear();
    } catch (const Error& e) {
      if (status_write_error_ != e.what()) log(LogLevel::error, e.what());
      status_write_error_ = e.what();
    }
    notifier_.status(status_line(status_));
  }

  Daemon d_;
  SignalFd& signals_;
  Notifier notifier_;
  DaemonStatus status_;
  RateMeter meter_{Clock::now()};
  std::optional<Pending> pending_;
  bool stopping_ = false;
  Clock::time_point last_report_{};
  Clock::time_point next_allowed_{};
  RetiredSources retired_;
  std::string last_source_error_;
  std::string status_write_error_;
};

}  // namespace

int run_loop(Daemon daemon, SignalFd& signals) { return Loop(std::move(daemon), signals).run(); }

}  // namespace shadescan
