#pragma once
// One acquired, configured and started libcamera camera. Constructed = streaming; destroyed =
// stopped, buffers freed, camera released. Frames arrive through on_frame on libcamera's own
// thread, which must never block: on_frame only copies and hands over.

#include <libcamera/camera.h>
#include <libcamera/framebuffer_allocator.h>
#include <libcamera/request.h>

#include <atomic>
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

  // Throws Error(device) naming the camera and the step that failed.
  LibcameraSession(std::shared_ptr<libcamera::Camera> camera, const LibcameraOptions& options,
                   FrameSink on_frame);
  ~LibcameraSession();
  LibcameraSession(const LibcameraSession&) = delete;
  LibcameraSession& operator=(const LibcameraSession&) = delete;

  bool disconnected() const { return disconnected_; }
  std::string id() const { return camera_->id(); }

 private:
  // The constructor's steps; on any failure the constructor undoes them with close(), as the
  // destructor does not run for an object whose constructor threw.
  void open(const LibcameraOptions& options);
  void close() noexcept;
  void configure(const LibcameraOptions& options);
  void map_planes();
  void on_request_completed(libcamera::Request* request);

  std::shared_ptr<libcamera::Camera> camera_;
  FrameSink on_frame_;
  bool acquired_ = false;
  bool started_ = false;
  std::atomic<bool> disconnected_{false};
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
