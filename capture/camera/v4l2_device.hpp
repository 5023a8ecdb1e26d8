#pragma once
// One streaming session of a V4L2 capture node: constructed = negotiated, buffers mapped and
// queued, STREAMON done; destroyed = STREAMOFF, every buffer unmapped, the fd closed. A failed
// device is never repaired in place: the owner destroys it and builds a new one.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/mapped_buffer.hpp"
#include "base/owned_fd.hpp"
#include "capture/camera/camera_sources.hpp"
#include "capture/camera/raw_frame.hpp"

namespace shadescan {

struct Capture {
  std::optional<RawFrame> frame;  // the newest good frame of this wake-up, if any
  std::uint64_t skipped = 0;      // older frames drained and re-queued unseen
  std::uint64_t refused = 0;      // frames that failed validation
  std::string refusal;            // why the last refused frame was refused
  bool woken = false;             // the wake fd fired (stop requested)
};

class V4l2Device {
 public:
  // Throws Error(device) naming the path and the step that failed.
  explicit V4l2Device(const V4l2Options& options);
  ~V4l2Device();
  V4l2Device(const V4l2Device&) = delete;
  V4l2Device& operator=(const V4l2Device&) = delete;

  // Waits up to timeout_ms for frames or for wake_fd. Throws Error(device) on timeout, EIO,
  // ENODEV or any other streaming failure: the session is then dead.
  Capture next_frames(int timeout_ms, int wake_fd);

  std::uint32_t fourcc() const { return fourcc_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int fps() const { return fps_; }

 private:
  void negotiate_format(const V4l2Options& options);
  void set_frame_rate(int fps);
  void map_buffers(int count);
  void queue(std::uint32_t index);
  [[noreturn]] void fail(const std::string& step) const;

  std::string path_;
  OwnedFd fd_;  // declared first: closed after the mappings go
  std::vector<MappedBuffer> buffers_;
  bool streaming_ = false;
  std::uint32_t fourcc_ = 0;
  int width_ = 0;
  int height_ = 0;
  int bytes_per_line_ = 0;
  int fps_ = 0;
};

}  // namespace shadescan
