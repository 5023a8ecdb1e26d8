// The libcamera source: a watcher thread finds the camera (or waits for one to appear), keeps a
// LibcameraSession running, and rebuilds it after a loss. Completed requests put frames into a
// one-slot mailbox from libcamera's thread; next() only waits on the mailbox.
//
// A loss is Camera::disconnected (a hotplug event, with udev); a buffer libcamera cancelled while
// streaming (the requeue's QBUF failed, as it does right after an unplug); or the watchdog: no
// frame for kStallLimit (kFirstFrameLimit before a start's first), or kFailedRun requests in a
// row without one. The last two work without
// hotplug events (libcamera's sysfs enumeration has none), the watchdog also for a camera that
// stops sending while still plugged in. After a loss the session AND the camera manager end: a
// manager that got no event still holds the dead camera (its video node opened once, at
// enumeration), and only a new manager enumerates again. For the same reason a manager that finds
// no camera it can open is replaced, with back-off (kFirstRestart doubling to kRestart), so a
// camera plugged in later is found without hotplug events too.
//
//   waiting ──camera found, session opens──▶ streaming ──disconnected/stall──▶ disconnected
//      ▲  └─ none: new manager (back-off)         ▲                              │
//      │                                         └──── session reopens ◀─────────┘

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "base/error.hpp"
#include "capture/camera/camera_manager.hpp"
#include "capture/camera/camera_sources.hpp"
#include "capture/camera/frame_check.hpp"
#include "capture/camera/frame_delivery.hpp"
#include "capture/camera/libcamera_session.hpp"
#include "capture/latest_slot.hpp"

namespace shadescan {
namespace {

// How often a missing camera is looked for again (libcamera's hotplug updates cameras(), and
// cameraAdded wakes the watcher at once), and how often a running session's watchdog looks (a
// disconnect or a refused buffer wakes the watcher at once: until the session ends, libcamera
// spins on the dead device's fd).
constexpr std::chrono::milliseconds kRescan{500};
constexpr std::chrono::milliseconds kWatch{100};
// A manager that has found no camera it could open is replaced, to enumerate again: first
// kFirstRestart after a loss, then after twice as long each time, up to kRestart.
constexpr std::chrono::milliseconds kFirstRestart{100};
constexpr std::chrono::milliseconds kRestart{1000};
// No frame for this long is a lost camera (a UVC camera at its slowest sends 5 fps); before the
// first frame of a start, kFirstFrameLimit: some cameras settle their exposure for over a
// second first, and a 1 s limit would restart them for good.
constexpr std::chrono::milliseconds kStallLimit{1000};
constexpr std::chrono::milliseconds kFirstFrameLimit{5000};
// Completed requests in a row without a frame (buffer errors) that count as a lost camera.
constexpr unsigned kFailedRun = 8;

class LibcameraSource final : public Source {
 public:
  explicit LibcameraSource(const LibcameraOptions& options)
      : options_(options), wanted_(options.camera.empty() ? std::string{"any"} : options.camera) {
    watcher_ = std::thread([this] { run(); });
  }

  ~LibcameraSource() override {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    slot_.close();
    watcher_.join();
  }

  std::optional<Frame> next(std::chrono::milliseconds timeout) override {
    return take_decoded_frame(
        slot_, timeout, delivered_, [this] { return "libcamera:" + camera_id(); }, mutex_, status_);
  }

  SourceStatus status() const override {
    std::lock_guard lock(mutex_);
    SourceStatus status = status_;
    status.dropped.superseded += replaced_;
    status.dropped.damaged += refused_;
    status.captured = delivered_ + status.dropped.total();
    return status;
  }

 private:
  std::string camera_id() const {
    std::lock_guard lock(mutex_);
    return active_id_;
  }

  void set_state(SourceState state, const std::string& error) {
    std::lock_guard lock(mutex_);
    status_.state = state;
    if (!error.empty()) status_.last_error = error;
  }

  std::shared_ptr<libcamera::Camera> find_camera(libcamera::CameraManager& manager) const {
    if (!options_.camera.empty()) return manager.get(options_.camera);
    const auto cameras = manager.cameras();
    return cameras.empty() ? nullptr : cameras.front();
  }

  // Why the running session counts as lost, or empty while it works.
  static std::string loss(const LibcameraSession& session, const std::string& id) {
    if (session.disconnected()) return "camera " + id + " disconnected";
    if (session.buffer_refused()) return "camera " + id + " refused a buffer (device lost)";
    const auto quiet = std::chrono::steady_clock::now() - session.last_frame();
    if (quiet > (session.has_delivered() ? kStallLimit : kFirstFrameLimit)) {
      return "camera " + id + ": no frame for " +
             std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(quiet).count()) +
             " ms";
    }
    if (session.failed_in_a_row() >= kFailedRun) {
      return "camera " + id + ": " + std::to_string(session.failed_in_a_row()) +
             " requests in a row failed";
    }
    return {};
  }

  std::shared_ptr<libcamera::CameraManager> start_manager() {
    try {
      auto manager = shared_camera_manager();
      manager->cameraAdded.connect(this, [this](std::shared_ptr<libcamera::Camera>) {
        std::lock_guard lock(mutex_);
        rescan_ = true;
        wake_.notify_all();
      });
      return manager;
    } catch (const Error& e) {
      set_state(SourceState::waiting, e.what());
      return nullptr;
    }
  }

  void end_manager(std::shared_ptr<libcamera::CameraManager>& manager) {
    if (!manager) return;
    manager->cameraAdded.disconnect(this);
    manager.reset();  // the last holder's reset stops it and destroys its cameras
  }

  // False when there is no camera, or it does not open (the state and error say which).
  bool open_session(libcamera::CameraManager& manager, std::unique_ptr<LibcameraSession>& session,
                    bool lost_once) {
    const auto camera = find_camera(manager);
    if (!camera) {
      set_state(lost_once ? SourceState::disconnected : SourceState::waiting,
                "waiting for camera " + wanted_);
      return false;
    }
    try {
      session = std::make_unique<LibcameraSession>(
          camera, options_,
          [this](RawFrame frame) {
            // On libcamera's thread: validate (cheap), hand over, never wait.
            if (frame_defect(frame.fourcc, frame.width, frame.height, frame.bytes_per_line,
                             frame.bytes)) {
              ++refused_;
            } else if (slot_.put(std::move(frame))) {
              ++replaced_;
            }
          },
          [this] {
            // On libcamera's thread: wake the watcher (which holds mutex_ only briefly).
            std::lock_guard lock(mutex_);
            rescan_ = true;
            wake_.notify_all();
          });
      std::lock_guard status_lock(mutex_);
      if (lost_once) ++status_.reconnects;
      status_.state = SourceState::streaming;
      active_id_ = camera->id();
      return true;
    } catch (const std::exception& e) {
      // The session undid its steps; a new manager may see a camera this one cannot open.
      set_state(lost_once ? SourceState::disconnected : SourceState::waiting, e.what());
      return false;
    }
  }

  void run() {
    using Clock = std::chrono::steady_clock;
    std::shared_ptr<libcamera::CameraManager> manager;
    auto manager_started = Clock::now();
    auto restart_delay = kRestart;
    std::unique_ptr<LibcameraSession> session;
    bool lost_once = false;
    std::unique_lock lock(mutex_);
    while (!stop_) {
      rescan_ = false;
      lock.unlock();
      if (!manager) {
        manager = start_manager();
        manager_started = Clock::now();
      }
      bool restart = false;
      if (session) {
        if (const std::string why = loss(*session, camera_id()); !why.empty()) {
          session.reset();  // stop (when it can), free buffers, release the camera
          lost_once = true;
          restart = true;
          restart_delay = kFirstRestart;
          set_state(SourceState::disconnected, why);
        }
      }
      if (manager && !session && !restart && !open_session(*manager, session, lost_once) &&
          Clock::now() - manager_started >= restart_delay) {
        restart = true;
        restart_delay = std::min(restart_delay * 2, kRestart);
      }
      if (restart) end_manager(manager);  // after the session: its camera dies with the manager
      lock.lock();
      if (restart) continue;  // enumerate again now
      const auto until_restart = std::chrono::duration_cast<std::chrono::milliseconds>(
          manager_started + restart_delay - Clock::now());
      const auto wait =
          session ? kWatch : std::clamp(until_restart, std::chrono::milliseconds{10}, kRescan);
      wake_.wait_for(lock, wait, [&] { return stop_ || rescan_; });
    }
    lock.unlock();
    session.reset();  // before the manager: a camera must be released while its manager runs
    end_manager(manager);
  }

  const LibcameraOptions options_;
  const std::string wanted_;  // the id, or "any", as status messages name it
  LatestSlot<RawFrame> slot_;
  // Written on libcamera's thread, lock-free: frames overwritten unseen, frames refused.
  std::atomic<std::uint64_t> replaced_{0};
  std::atomic<std::uint64_t> refused_{0};
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool rescan_ = false;  // a camera was added, or the session lost its camera: look now
  SourceStatus status_;
  std::string active_id_;
  std::uint64_t delivered_ = 0;
  std::thread watcher_;
};

}  // namespace

std::unique_ptr<Source> make_libcamera_source(const LibcameraOptions& options) {
  if (options.width <= 0 || options.height <= 0) {
    throw Error(ErrorKind::config, "source.width/height: must be positive");
  }
  return std::make_unique<LibcameraSource>(options);
}

}  // namespace shadescan
