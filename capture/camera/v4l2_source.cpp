// The V4L2 source: a capture thread runs the device state machine and leaves the newest frame
// in a one-slot mailbox; next() only waits on that mailbox, so it never blocks longer than its
// timeout whatever the camera does.
//
//   opening ──open ok──▶ streaming ──timeout/EIO/ENODEV──▶ disconnected ──back-off, reopen──┐
//      │                    ▲                                                            │
//      └─open fails─▶ waiting (retries with back-off)        ◀───────────────────────────┘

#include <sys/eventfd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "base/error.hpp"
#include "base/owned_fd.hpp"
#include "capture/camera/camera_sources.hpp"
#include "capture/camera/frame_delivery.hpp"
#include "capture/camera/v4l2_device.hpp"
#include "capture/latest_slot.hpp"

namespace shadescan {
namespace {

void validate(const V4l2Options& o) {
  const auto bad = [](const std::string& what) { throw Error(ErrorKind::config, what); };
  if (o.device.empty()) bad("source.device: empty device path");
  if (o.format != "auto" && o.format != "yuyv" && o.format != "mjpeg" && o.format != "grey") {
    bad("source.format: '" + o.format + "' is not one of auto, yuyv, mjpeg, grey");
  }
  if (o.width <= 0 || o.height <= 0) bad("source.width/height: must be positive");
  if (o.fps <= 0) bad("source.fps: must be positive");
  if (o.buffers < 1 || o.buffers > 32) bad("source.buffers: must be between 1 and 32");
  if (o.timeout_ms <= 0) bad("source.timeout_ms: must be positive");
  if (o.reconnect_min_ms <= 0 || o.reconnect_max_ms < o.reconnect_min_ms) {
    bad("reconnect back-off: need 0 < min <= max");
  }
}

class V4l2Source final : public Source {
 public:
  explicit V4l2Source(const V4l2Options& options)
      : options_(options), wake_(eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {
    if (!wake_) throw Error(ErrorKind::device, "eventfd failed");
    capture_thread_ = std::thread([this] { run(); });
  }

  ~V4l2Source() override {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_.get(), &one, sizeof one);
    stopped_.notify_all();
    slot_.close();
    capture_thread_.join();
  }

  std::optional<Frame> next(std::chrono::milliseconds timeout) override {
    return take_decoded_frame(
        slot_, timeout, delivered_, [this] { return options_.device; }, mutex_, status_);
  }

  SourceStatus status() const override {
    std::lock_guard lock(mutex_);
    SourceStatus status = status_;
    status.captured = delivered_ + status.dropped.total();
    return status;
  }

 private:
  void set_state(SourceState state, const std::string& error) {
    std::lock_guard lock(mutex_);
    status_.state = state;
    if (!error.empty()) status_.last_error = error;
  }

  // Sleeps for the back-off, or less when the source is being destroyed. False = stop.
  bool back_off(std::chrono::milliseconds& delay) {
    std::unique_lock lock(mutex_);
    stopped_.wait_for(lock, delay, [&] { return stop_; });
    delay = std::min(delay * 2, std::chrono::milliseconds(options_.reconnect_max_ms));
    return !stop_;
  }

  bool stopping() {
    std::lock_guard lock(mutex_);
    return stop_;
  }

  void run() {
    const auto initial = std::chrono::milliseconds(options_.reconnect_min_ms);
    auto delay = initial;
    bool lost_once = false;
    while (!stopping()) {
      std::optional<V4l2Device> device;
      try {
        device.emplace(options_);
      } catch (const std::exception& e) {  // Error(device) mostly; never let the thread die
        set_state(lost_once ? SourceState::disconnected : SourceState::waiting, e.what());
        if (!back_off(delay)) return;
        continue;
      }
      {
        std::lock_guard lock(mutex_);
        if (lost_once) ++status_.reconnects;
        status_.state = SourceState::streaming;
      }
      try {
        stream(*device, delay, initial);
      } catch (const std::exception& e) {
        lost_once = true;
        set_state(SourceState::disconnected, e.what());
      }
      device.reset();  // full teardown: STREAMOFF, munmap, close
      if (stopping() || !back_off(delay)) return;
    }
  }

  void stream(V4l2Device& device, std::chrono::milliseconds& delay,
              std::chrono::milliseconds initial) {
    for (;;) {
      Capture capture = device.next_frames(options_.timeout_ms, wake_.get());
      if (capture.woken) return;
      bool replaced = false;
      if (capture.frame) {
        delay = initial;  // the camera works again: the next loss starts a fresh back-off
        replaced = slot_.put(std::move(*capture.frame));
      }
      std::lock_guard lock(mutex_);
      status_.dropped.superseded += capture.skipped + (replaced ? 1 : 0);
      status_.dropped.damaged += capture.refused;
      if (capture.refused > 0) status_.last_error = capture.refusal;
    }
  }

  const V4l2Options options_;
  OwnedFd wake_;
  LatestSlot<RawFrame> slot_;
  mutable std::mutex mutex_;
  std::condition_variable stopped_;
  bool stop_ = false;
  SourceStatus status_;
  std::uint64_t delivered_ = 0;  // only next() touches it
  std::thread capture_thread_;   // last: started after everything it uses exists
};

}  // namespace

std::unique_ptr<Source> make_v4l2_source(const V4l2Options& options) {
  validate(options);
  return std::make_unique<V4l2Source>(options);
}

}  // namespace shadescan
