#pragma once
// One acquired, configured and started libcamera camera. Constructed = streaming; destroyed =
// stopped, buffers freed, camera released. Frames arrive through on_frame on libcamera's own
// thread, which must never block: on_frame only copies and hands over.
//
// A camera whose device died without libcamera being told (no hotplug event: sysfs
// enumeration, or an unplug udev has not reported yet) cannot be stopped: its STREAMOFF fails,
// its requests never complete, and libcamera 0.0.3 asserts (aborts the process) in
// Camera::stop(). The destructor therefore first probes the device with one spare request: a
// QBUF on a dead node fails and libcamera cancels that request's buffer. A blocking call on
// libcamera's thread then returns only after every message posted before it (the probe's queueing
// included) was handled, so the answer is known, and nothing libcamera still has to do refers to
// a request, when they are freed. A dead camera is left running (its buffers freed, nothing of it
// touched again) for its manager's end to destroy; the owner must then end that manager before it
// can use the camera again.

#include <libcamera/camera.h>
#include <libcamera/framebuffer_allocator.h>
#include <libcamera/request.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/mapped_buffer.hpp"
#include "capture/camera/camera_sources.hpp"
#include "capture/camera/raw_frame.hpp"

namespace shadescan {

class LibcameraSession {
 public:
  using FrameSink = std::function<void(RawFrame)>;

  // Throws Error(device) naming the camera and the step that failed. on_lost, if given, is
  // called (on libcamera's thread, must not block) when disconnected() or buffer_refused()
  // becomes true, so that the owner need not poll for it.
  LibcameraSession(std::shared_ptr<libcamera::Camera> camera, const LibcameraOptions& options,
                   FrameSink on_frame, std::function<void()> on_lost = {});
  ~LibcameraSession();
  LibcameraSession(const LibcameraSession&) = delete;
  LibcameraSession& operator=(const LibcameraSession&) = delete;

  bool disconnected() const { return disconnected_; }
  std::string id() const { return camera_->id(); }
  // The last successful frame (the start, before the first): a watchdog's measure of a stall.
  std::chrono::steady_clock::time_point last_frame() const {
    return std::chrono::steady_clock::time_point{
        std::chrono::steady_clock::duration{last_frame_.load()}};
  }
  // Whether a frame has come since the start: until then the camera may still be settling.
  bool has_delivered() const { return delivered_; }
  // Requests completed in a row without a frame (buffer errors): a camera that runs but fails.
  unsigned failed_in_a_row() const { return failed_in_a_row_; }
  // True once libcamera cancelled a buffer while streaming: the requeue of a completed request
  // failed (QBUF), as it does at once when the device is unplugged. Reported without hotplug.
  bool buffer_refused() const { return buffer_refused_; }

 private:
  // The constructor's steps; on any failure the constructor undoes them with close(), as the
  // destructor does not run for an object whose constructor threw.
  void open(const LibcameraOptions& options);
  void close() noexcept;
  void configure(const LibcameraOptions& options);
  void map_planes();
  void on_request_completed(libcamera::Request* request);
  void on_buffer_completed(libcamera::Request* request, libcamera::FrameBuffer* buffer);
  // Returns once libcamera's thread has handled everything posted to it before this call.
  void drain() noexcept;

  std::shared_ptr<libcamera::Camera> camera_;
  FrameSink on_frame_;
  std::function<void()> on_lost_;
  bool acquired_ = false;
  bool started_ = false;
  std::atomic<bool> disconnected_{false};
  std::atomic<bool> closing_{false};  // from here on a cancelled buffer is the teardown's
  std::atomic<bool> buffer_refused_{false};
  std::atomic<std::chrono::steady_clock::rep> last_frame_{0};
  std::atomic<bool> delivered_{false};
  std::atomic<unsigned> failed_in_a_row_{0};
  // The probe: one request kept out of the stream, and whether libcamera cancelled its buffer.
  std::atomic<libcamera::Request*> probe_{nullptr};
  std::atomic<bool> probe_cancelled_{false};
  std::unique_ptr<libcamera::CameraConfiguration> config_;
  libcamera::Stream* stream_ = nullptr;
  std::uint32_t fourcc_ = 0;  // the V4L2 fourcc the frames are handed over as
  int width_ = 0;
  int height_ = 0;
  int stride_ = 0;
  std::unique_ptr<libcamera::FrameBufferAllocator> allocator_;
  std::vector<std::unique_ptr<libcamera::Request>> requests_;
  std::map<int, MappedBuffer> mappings_;  // one mapping per dmabuf fd, however many planes
};

}  // namespace shadescan
