#include "daemon/loop.hpp"

#include <csignal>
#include <cstdlib>
#include <map>
#include <optional>

#include "base/error.hpp"
#include "base/files.hpp"
#include "daemon/frame_id.hpp"
#include "daemon/frame_result.hpp"
#include "daemon/log.hpp"
#include "daemon/make_source.hpp"
#include "daemon/metrics.hpp"
#include "daemon/notify.hpp"
#include "daemon/status.hpp"
#include "daemon/worker_pool.hpp"

namespace shadescan {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr auto report_period = milliseconds(500);       // "at least once a second"
constexpr auto retry_period = std::chrono::seconds(1);  // a full disk is polled, not watched
constexpr milliseconds tick{100};  // longest wait before signals are looked at again
// systemd's TimeoutStopSec is 10 s and the promise is 5 s: frames in flight get this long to
// finish after SIGTERM; the rest are abandoned, their inputs left for the next run.
constexpr auto stop_grace = std::chrono::milliseconds(3500);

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

// A frame handed to the workers: what the source needs to retire it, without its pixels.
struct InFlight {
  Frame frame;
  Clock::time_point started;
};

// A frame the workers finished, waiting for its turn to be published.
struct Ready {
  Finished finished;
  Clock::time_point started;  // when it was taken from the source
};

class Loop {
 public:
  Loop(Daemon daemon, SignalFd& signals) : d_(std::move(daemon)), signals_(signals) {
    status_.source_kind = to_string(d_.config.source.kind);
    d_.source->hand_out_encoded();
    make_pool();
  }

  int run() {
    status_.state = DaemonState::running;
    log(LogLevel::notice, "shadescand: " + status_.source_kind + " source, " +
                              std::to_string(pool_->workers()) + " pipeline workers, spool " +
                              d_.spool->root().string());
    notifier_.ready();
    report(true);
    bool finished = false;
    while (!stopping_) {
      handle_signals(milliseconds(0));
      if (stopping_) break;
      report(false);
      notifier_.watchdog_tick();
      collect(milliseconds(0));
      publish_ready();
      if (deferred_ && in_flight_.empty() && (ready_.empty() || blocked_)) {
        release_ready();  // a full spool must not hold a reload back
        apply_deferred();
      }
      if (d_.source->status().state == SourceState::finished) {
        if (idle()) {
          finished = true;
          break;
        }
        collect(tick);  // the last frames are still in the pipeline
        continue;
      }
      if (!can_take()) {
        // Full pool, a blocked spool or a reload waiting for the frames in flight.
        if (pool_->in_flight() > 0 && !blocked_) {
          collect(tick);
        } else {
          handle_signals(blocked_ ? std::min(tick, until(next_try_)) : tick);
        }
        continue;
      }
      // max_fps: the next frame is taken no earlier than this. A live source meanwhile keeps
      // only its newest frame, counting the others as superseded; a file-backed one waits.
      if (const Clock::time_point now = Clock::now(); now < next_allowed_) {
        if (pool_->in_flight() > 0) {
          collect(std::min(tick, until(next_allowed_)));
        } else {
          handle_signals(std::min(tick, until(next_allowed_)));
        }
        continue;
      }
      std::optional<Frame> frame;
      try {
        // Short waits while results may come back, so that publishing never lags a frame.
        frame = d_.source->next(pool_->in_flight() > 0 ? milliseconds(10) : tick);
      } catch (const std::exception& e) {
        return fatal(std::string("source: ") + e.what());
      }
      if (!frame) continue;
      if (d_.config.source.max_fps > 0)
        next_allowed_ =
            Clock::now() + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(1.0 / d_.config.source.max_fps));
      submit(std::move(*frame));
    }
    return shut_down(finished);
  }

 private:
  static milliseconds until(Clock::time_point t) {
    return std::max(milliseconds(1),
                    std::chrono::duration_cast<milliseconds>(t - Clock::now()) + milliseconds(1));
  }

  void make_pool() {
    pool_.reset();
    pool_ =
        std::make_unique<WorkerPool>(d_.config.workers > 0 ? d_.config.workers : default_workers());
    status_.workers = pool_->workers();
  }

  bool idle() const { return in_flight_.empty() && ready_.empty(); }
  // A file-backed source's next input waits queued for a worker, one per worker: measured on the
  // replay, 1.35-1.5x the frames a second, a worker no longer idle while this thread fsyncs. A
  // live frame is taken only for a free worker: a queued one would be older when published.
  bool can_take() const {
    return !blocked_ && !deferred_ && pool_->has_room(d_.source->live() ? 1 : 2);
  }

  int fatal(const std::string& why) {
    log(LogLevel::error, "shadescand: " + why);
    status_.state = DaemonState::failed;
    status_.last_error = why;
    abandon_in_flight();
    report(true);
    if (abandoned_) std::_Exit(1);
    return 1;
  }

  void submit(Frame frame) {
    const std::uint64_t order = next_order_++;
    Job job;
    job.order = order;
    job.id = frame_id(frame);
    job.params = d_.config.pipeline;
    job.background = d_.config.background;
    // Failures of a quarantining source go to failed/, on this thread; everything else is
    // staged for out/ by the worker.
    job.spool = d_.spool.get();
    job.formats = d_.config.output.formats;
    job.preview_size = d_.config.output.preview_size;
    InFlight& f = in_flight_[order];
    f.frame.origin = frame.origin;  // what the source needs to retire it, not the pixels
    f.frame.sequence = frame.sequence;
    f.frame.content_key = frame.content_key;
    f.frame.captured_at = frame.captured_at;
    f.started = Clock::now();
    job.frame = std::move(frame);
    pool_->submit(std::move(job));
  }

  void collect(milliseconds wait) {
    while (std::optional<Finished> f = pool_->next_finished(wait)) {
      wait = milliseconds(0);
      const auto taken = in_flight_.find(f->order);
      Clock::time_point started = Clock::now();
      if (taken != in_flight_.end()) {
        started = taken->second.started;
        in_flight_.erase(taken);
      }
      ready_.emplace(f->order, Ready{std::move(*f), started});
    }
  }

  // Results in capture order: a frame finished early waits for the ones taken before it.
  void publish_ready() {
    while (!ready_.empty() && ready_.begin()->first == next_publish_) {
      if (blocked_ && Clock::now() < next_try_) return;
      if (!deliver(ready_.begin()->second)) return;
      ready_.erase(ready_.begin());
      ++next_publish_;
    }
  }

  void handle_signals(milliseconds wait) {
    while (std::optional<int> sig = signals_.next(wait)) {
      wait = milliseconds(0);
      if (*sig == SIGHUP) {
        reload();
      } else if (!stopping_) {
        log(LogLevel::notice, std::string("shadescand: ") +
                                  (*sig == SIGINT ? "SIGINT" : "SIGTERM") +
                                  ", stopping after the frames in flight");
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
    const bool reopen = new_spool || !same_source(next.source, d_.config.source) ||
                        inbox_path(next) != inbox_path(d_.config) ||
                        next.pipeline.max_pixels != d_.config.pipeline.max_pixels ||
                        next.workers != d_.config.workers;
    if (reopen) {
      // Source, spool and workers change only between frames: the frames in flight finish and
      // are published with what they were taken with.
      deferred_ = std::move(next);
      if (!idle())
        log(LogLevel::notice, "reload: applying after the " +
                                  std::to_string(in_flight_.size() + ready_.size()) +
                                  " frames in flight");
      if (idle()) apply_deferred();
      return;
    }
    d_.config = std::move(next);
    log(LogLevel::notice, "reload: configuration " + d_.config_path.string() + " applied");
    notifier_.ready();
  }

  void apply_deferred() {
    Config next = std::move(*deferred_);
    deferred_.reset();
    if (reopen(next, next.output.spool != d_.config.output.spool)) {
      const bool new_workers = next.workers != d_.config.workers;
      d_.config = std::move(next);
      status_.source_kind = to_string(d_.config.source.kind);
      if (new_workers) make_pool();
      log(LogLevel::notice, "reload: configuration " + d_.config_path.string() + " applied");
    }
    notifier_.ready();
  }

  // Replaces spool and source for a reload; false (and the old ones kept) when the new fail.
  // Called only when nothing is in flight.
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
    blocked_ = false;
    retired_.retire(d_.source->status());
    d_.source.reset();  // it lets go of its inputs before the new one scans for them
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

  // Puts a result into the spool; false when the spool refuses (it is then retried).
  bool deliver(Ready& ready) {
    Finished& f = ready.finished;
    const FrameResult& r = f.result;
    std::string quarantined_as;
    bool quarantine = false;
    try {
      // Staged on this thread when the worker's staging failed; a model the writers refuse
      // makes the frame a failure here as there (stage_frame), before it is sorted.
      if (!f.staged && r.ok())
        f.staged = stage_frame(*d_.spool, f.result, d_.config.output.formats, f.frame.bgr,
                               d_.config.output.preview_size);
      quarantine = !r.ok() && d_.source->quarantines_failures();
      if (quarantine) {
        f.staged.reset();
        quarantined_as = d_.spool->write_failure(f.frame.origin, r);
      } else if (f.staged) {
        StagedPublish staged = std::move(*f.staged);
        f.staged.reset();  // a failed commit is retried by publishing again
        d_.spool->commit(std::move(staged));
      } else {
        d_.spool->publish(r, d_.config.output.formats, f.frame.bgr, d_.config.output.preview_size);
      }
      d_.spool->retain(d_.config.output.keep);
    } catch (const Error& e) {
      const std::string why = "cannot publish " + r.id + " (" + f.frame.origin + "): " + e.what();
      if (!blocked_ || status_.last_error != why)
        log(LogLevel::error, why + "; input kept, retrying every second");
      blocked_ = true;
      status_.state = DaemonState::blocked;
      status_.last_error = why;
      next_try_ = Clock::now() + retry_period;
      report(true);
      return false;
    }
    if (blocked_) {
      log(LogLevel::notice, "spool writable again, publishing resumed");
      blocked_ = false;
      status_.state = stopping_ ? DaemonState::stopping : DaemonState::running;
    }
    metrics_.frame.observe(std::chrono::duration<double>(Clock::now() - ready.started).count());
    if (r.ok()) {
      ++status_.frames_published;
      metrics_.published(r.timings, std::chrono::system_clock::now());
      log(LogLevel::info, "published " + r.id + " (" + f.frame.origin +
                              "): " + std::to_string(r.vertices) + " vertices, " +
                              std::to_string(r.faces) + " faces");
      d_.source->acknowledge(f.frame, FrameOutcome::published);
    } else {
      ++status_.frames_failed;
      ++metrics_.failed[r.error_kind.value_or(ErrorKind::internal)];
      log(LogLevel::warning, "failed " + r.id + " (" + f.frame.origin + "): " + r.error);
      status_.last_error = f.frame.origin + ": " + r.error;
      if (quarantine) {
        d_.source->quarantine(f.frame, quarantined_as);
      } else {
        d_.source->acknowledge(f.frame, FrameOutcome::failed);
      }
    }
    meter_.tick(Clock::now());
    return true;
  }

  void release_ready() {
    for (auto& [order, r] : ready_)
      d_.source->acknowledge(r.finished.frame, FrameOutcome::released);
    if (!ready_.empty()) next_publish_ = ready_.rbegin()->first + 1;
    ready_.clear();
  }

  // Frames not finished or not published are released: a watch input stays in processing/
  // for the next run, without counting an attempt. Workers still busy are abandoned.
  void abandon_in_flight() {
    release_ready();
    if (in_flight_.empty()) return;
    for (auto& [order, f] : in_flight_) d_.source->acknowledge(f.frame, FrameOutcome::released);
    log(LogLevel::warning, "shadescand: " + std::to_string(in_flight_.size()) +
                               " frames still in the pipeline abandoned; their inputs are kept "
                               "for the next run");
    in_flight_.clear();
    pool_->abandon();
    abandoned_ = true;
  }

  int shut_down(bool finished) {
    status_.state = DaemonState::stopping;
    notifier_.stopping();
    report(true);
    const Clock::time_point deadline = Clock::now() + stop_grace;
    while (!idle() && Clock::now() < deadline) {
      collect(std::min(milliseconds(50), until(deadline)));
      publish_ready();
      if (blocked_ && pool_->in_flight() == 0) break;  // a full disk: the input is kept
      report(false);
      notifier_.watchdog_tick();
      handle_signals(milliseconds(0));
    }
    abandon_in_flight();
    status_.state = DaemonState::stopped;
    report(true);
    log(LogLevel::notice, finished ? "shadescand: replay finished" : "shadescand: stopped");
    // Abandoned threads are still inside the pipeline: unwinding (static destructors, the pool)
    // would pull memory from under them. Everything of value is already fsynced in the spool.
    if (abandoned_) std::_Exit(0);
    return 0;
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
    status_.frames_in_flight = static_cast<int>(in_flight_.size() + ready_.size());
    status_.frame_seconds =
        in_flight_.empty()
            ? 0.0
            : std::chrono::duration<double>(now - in_flight_.begin()->second.started).count();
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
    // The default file is in the spool, staged in tmp/ as status.json is (tmp/ is emptied at
    // start); one set elsewhere, a collector's folder perhaps on another mount, beside itself.
    const std::filesystem::path metrics = metrics_path(d_.config);
    try {
      write_file_atomic(
          metrics, metrics_text(status_, metrics_),
          d_.config.output.metrics.empty() ? d_.spool->tmp() : std::filesystem::path());
      metrics_write_error_.clear();
      // A reload moved the file: the old one would be read on, its numbers frozen, beside the
      // new one's same series.
      if (!metrics_written_.empty() && metrics_written_ != metrics) {
        std::error_code ignored;
        std::filesystem::remove(metrics_written_, ignored);
      }
      metrics_written_ = metrics;
    } catch (const Error& e) {
      if (metrics_write_error_ != e.what())
        log(LogLevel::error, std::string("metrics: ") + e.what());
      metrics_write_error_ = e.what();
    }
    notifier_.status(status_line(status_));
  }

  Daemon d_;
  SignalFd& signals_;
  Notifier notifier_;
  DaemonStatus status_;
  DaemonMetrics metrics_;
  RateMeter meter_{Clock::now()};
  std::unique_ptr<WorkerPool> pool_;
  std::map<std::uint64_t, InFlight> in_flight_;  // by capture order
  std::map<std::uint64_t, Ready> ready_;         // finished, waiting for their turn
  std::uint64_t next_order_ = 0;
  std::uint64_t next_publish_ = 0;
  bool blocked_ = false;  // the spool refused the next result; retried at next_try_
  Clock::time_point next_try_{};
  std::optional<Config> deferred_;  // a reload that waits for the frames in flight
  bool stopping_ = false;
  bool abandoned_ = false;
  Clock::time_point last_report_{};
  Clock::time_point next_allowed_{};
  RetiredSources retired_;
  std::string last_source_error_;
  std::string status_write_error_;
  std::string metrics_write_error_;
  std::filesystem::path metrics_written_;  // where the metrics were last written
};

}  // namespace

int run_loop(Daemon daemon, SignalFd& signals) { return Loop(std::move(daemon), signals).run(); }

}  // namespace shadescan
