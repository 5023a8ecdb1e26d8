// The libcamera source: a watcher thread finds the camera (or waits for one to appear), keeps a
// LibcameraSession running, and rebuilds it after a disconnect. Completed requests put frames
// into a one-slot mailbox from libcamera's thread; next() only waits on the mailbox.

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

// How often a missing camera is looked for again; libcamera's hotplug updates cameras().
constexpr std::chrono::milliseconds kRescan{500};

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

  void run() {
    std::shared_ptr<libcamera::CameraManager> manager;
    std::unique_ptr<LibcameraSession> session;
    bool lost_once = false;
    std::unique_lock lock(mutex_);
    while (!stop_) {
      lock.unlock();
      if (!manager) {
        try {
          manager = shared_camera_manager();
        } catch (const Error& e) {
          set_state(SourceState::waiting, e.what());
        }
      }
      if (manager && session && session->disconnected()) {
        session.reset();  // stop, free buffers, release the camera
        lost_once = true;
        set_state(SourceState::disconnected, "camera " + wanted_ + " disconnected");
      }
      if (manager && !session) {
        if (auto camera = find_camera(*manager)) {
          try {
            session = std::make_unique<LibcameraSession>(camera, options_, [this](RawFrame frame) {
              // On libcamera's thread: validate (cheap), hand over, never wait.
              if (frame_defect(frame.fourcc, frame.width, frame.height, frame.bytes_per_line,
                               frame.bytes)) {
                ++refused_;
              } else if (slot_.put(std::move(frame))) {
                ++replaced_;
              }
            });
            std::lock_guard status_lock(mutex_);
            if (lost_once) ++status_.reconnects;
            status_.state = SourceState::streaming;
            active_id_ = camera->id();
          } catch (const std::exception& e) {
            set_state(lost_once ? SourceState::disconnected : SourceState::waiting, e.what());
          }
        } else {
          set_state(lost_once ? SourceState::disconnected : SourceState::waiting,
                    "waiting for camera " + wanted_);
        }
      }
      lock.lock();
      wake_.wait_for(lock, kRescan, [&] { return stop_; });
    }
    lock.unlock();
    session.reset();  // before the manager: a camera must be released while its manager runs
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
