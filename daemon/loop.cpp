#include "loop.hpp"

#include <csignal>
#include <optional>

#include "capture_thread.hpp"
#include "frame_id.hpp"
#include "log.hpp"
#include "make_source.hpp"
#include "notify.hpp"
#include "pipeline/error.hpp"
#include "process_frame.hpp"
#include "status.hpp"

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
  std::string id;
  FrameResult result;
  Clock::time_point next_try{};
};

class Loop {
 public:
  Loop(Daemon daemon, SignalFd& signals) : d_(std::move(daemon)), signals_(signals) {
    status_.source_kind = to_string(d_.config.source.kind);
  }

  int run() {
    capture_ = std::make_unique<CaptureThread>(std::move(d_.source));
    status_.state = "running";
    log(LogLevel::notice,
        "shadescand: " + status_.source_kind + " source, spool " + d_.spool->root().string());
    notifier_.ready();
    report(true);
    bool finished = false;
    while (!stopping_) {
      handle_signals(milliseconds(0));
      if (stopping_) break;
      if (const std::string e = capture_->fatal_error(); !e.empty()) return fatal("source: " + e);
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
      if (capture_->drained()) {
        finished = true;
        break;
      }
      const bool live = capture_->source().live();
      const Clock::time_point now = Clock::now();
      if (!live && now < next_allowed_) {  // max_fps throttles a file-backed source
        handle_signals(std::min(
            tick, std::chrono::duration_cast<milliseconds>(next_allowed_ - now) + milliseconds(1)));
        continue;
      }
      std::optional<Frame> frame = capture_->pop(tick);
      if (!frame) continue;
      if (live && Clock::now() < next_allowed_) {  // and thins out a live one
        ++throttled_;
        continue;
      }
      if (d_.config.source.max_fps > 0)
        next_allowed_ =
            Clock::now() + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(1.0 / d_.config.source.max_fps));
      process(std::move(*frame));
    }
    status_.state = "stopping";
    notifier_.stopping();
    report(true);
    if (pending_) capture_->source().acknowledge(pending_->frame, FrameOutcome::released);
    capture_->stop();
    status_.state = "stopped";
    report(true);
    log(LogLevel::notice, finished ? "shadescand: replay finished" : "shadescand: stopped");
    return 0;
  }

 private:
  int fatal(const std::string& why) {
    log(LogLevel::error, "shadescand: " + why);
    status_.state = "failed";
    status_.last_error = why;
    report(true);
    capture_->stop();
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
    if (pending_) capture_->source().acknowledge(pending_->frame, FrameOutcome::released);
    pending_.reset();
    capture_->stop();
    captured_base_ += capture_->captured();
    dropped_base_ += capture_->dropped() + capture_->source().status().dropped;
    reconnects_base_ += capture_->source().status().reconnects;
    try {
      capture_ = std::make_unique<CaptureThread>(make_source(next, spool ? *spool : *d_.spool));
    } catch (const Error& e) {
      log(LogLevel::error,
          std::string("reload: ") + e.what() + "; keeping the running configuration");
      capture_ = std::make_unique<CaptureThread>(make_source(d_.config, *d_.spool));
      return false;
    }
    if (spool) d_.spool = std::move(spool);
    return true;
  }

  void process(Frame frame) {
    capture_->source().begin_processing(frame);
    Pending p;
    p.id = frame_id(frame);
    p.result = process_frame(frame, d_.config.pipeline, p.id);
    p.frame = std::move(frame);
    pending_ = std::move(p);
    deliver();
  }

  // Puts the pending result into the spool, or keeps it for a retry when the spool refuses.
  void deliver() {
    Pending& p = *pending_;
    const bool quarantine = !p.result.ok() && d_.config.source.kind == SourceKind::watch;
    try {
      if (quarantine) {
        d_.spool->write_failure(p.frame.origin, p.result.record);
      } else {
        d_.spool->publish(p.id, p.result.model.get(), d_.config.output.formats, p.frame.bgr,
                          p.result.record);
      }
      d_.spool->retain(d_.config.output.keep);
    } catch (const Error& e) {
      const std::string why = "cannot publish " + p.id + " (" + p.frame.origin + "): " + e.what();
      if (status_.state != "blocked" || status_.last_error != why)
        log(LogLevel::error, why + "; input kept, retrying every second");
      status_.state = "blocked";
      status_.last_error = why;
      p.next_try = Clock::now() + retry_period;
      report(true);
      return;
    }
    if (status_.state == "blocked") {
      log(LogLevel::notice, "spool writable again, publishing resumed");
      status_.state = "running";
    }
    if (p.result.ok()) {
      ++status_.frames_published;
      log(LogLevel::info, "published " + p.id + " (" + p.frame.origin +
                              "): " + p.result.record["vertices"].dump() + " vertices, " +
                              p.result.record["faces"].dump() + " faces");
      capture_->source().acknowledge(p.frame, FrameOutcome::published);
    } else {
      ++status_.frames_failed;
      const std::string error = p.result.record["error"].get<std::string>();
      log(LogLevel::warning, "failed " + p.id + " (" + p.frame.origin + "): " + error);
      status_.last_error = p.frame.origin + ": " + error;
      capture_->source().acknowledge(p.frame, FrameOutcome::failed);
    }
    meter_.tick(Clock::now());
    pending_.reset();
  }

  void report(bool force) {
    const Clock::time_point now = Clock::now();
    if (!force && now - last_report_ < report_period) return;
    last_report_ = now;
    const SourceStatus source = capture_ ? capture_->source().status() : SourceStatus{};
    status_.source_state = to_string(source.state);
    status_.frames_captured = captured_base_ + (capture_ ? capture_->captured() : 0);
    status_.frames_dropped =
        dropped_base_ + throttled_ + (capture_ ? capture_->dropped() : 0) + source.dropped;
    status_.reconnects = reconnects_base_ + source.reconnects;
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
  std::unique_ptr<CaptureThread> capture_;
  DaemonStatus status_;
  RateMeter meter_{Clock::now()};
  std::optional<Pending> pending_;
  bool stopping_ = false;
  Clock::time_point last_report_{};
  Clock::time_point next_allowed_{};
  std::uint64_t throttled_ = 0;  // live frames skipped for max_fps
  std::uint64_t captured_base_ = 0, dropped_base_ = 0, reconnects_base_ = 0;  // earlier sources
  std::string last_source_error_;
  std::string status_write_error_;
};

}  // namespace

int run_loop(Daemon daemon, SignalFd& signals) { return Loop(std::move(daemon), signals).run(); }

}  // namespace shadescan
