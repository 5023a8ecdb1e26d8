#include "capture/camera/v4l2_device.hpp"
#include "base/text.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "base/error.hpp"
#include "capture/camera/frame_check.hpp"
#include "capture/camera/v4l2_formats.hpp"

namespace shadescan {
namespace {

std::uint32_t fourcc_of(const std::string& format) {
  if (format == "yuyv") return V4L2_PIX_FMT_YUYV;
  if (format == "mjpeg") return V4L2_PIX_FMT_MJPEG;
  if (format == "grey") return V4L2_PIX_FMT_GREY;
  return 0;
}

// "auto" prefers YUYV (exact pixels, no decoding; 640x480@30 fits USB 2.0), then MJPEG, then GREY.
std::uint32_t choose_fourcc(const std::string& wanted, const std::vector<V4l2Format>& offered,
                            const std::string& path) {
  const auto has = [&](std::uint32_t fourcc) {
    return std::any_of(offered.begin(), offered.end(),
                       [&](const V4l2Format& f) { return f.fourcc == fourcc; });
  };
  std::vector<std::string> names;
  for (const V4l2Format& f : offered) names.push_back(fourcc_to_string(f.fourcc));
  const std::string list = names.empty() ? "none" : join(names);
  if (wanted != "auto") {
    const std::uint32_t fourcc = fourcc_of(wanted);
    if (!has(fourcc)) {
      throw Error(ErrorKind::device,
                  path + " does not offer format " + wanted + " (it offers " + list + ")");
    }
    return fourcc;
  }
  for (const std::uint32_t fourcc : {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_GREY}) {
    if (has(fourcc)) return fourcc;
  }
  throw Error(ErrorKind::device,
              path + " offers no format shadescan can convert (it offers " + list + ")");
}

// The advertised discrete size nearest to the request; the request itself for ranges.
FrameSize choose_size(const V4l2Format& format, int width, int height) {
  if (format.sizes.empty()) return {width, height};
  return *std::min_element(format.sizes.begin(), format.sizes.end(),
                           [&](const FrameSize& a, const FrameSize& b) {
                             return std::abs(a.width - width) + std::abs(a.height - height) <
                                    std::abs(b.width - width) + std::abs(b.height - height);
                           });
}

}  // namespace

V4l2Device::V4l2Device(const V4l2Options& options) : path_(options.device) {
  fd_ = OwnedFd(::open(path_.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC));
  if (!fd_) fail("cannot open");
  const V4l2Identity identity = query_identity(fd_.get(), path_);
  if (!identity.capture || !identity.streaming) {
    throw Error(ErrorKind::device, path_ + " (" + identity.card +
                                       ") is not a video capture device with streaming I/O");
  }
  negotiate_format(options);
  set_frame_rate(options.fps);
  map_buffers(options.buffers);
  for (std::uint32_t i = 0; i < buffers_.size(); ++i) queue(i);
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_.get(), VIDIOC_STREAMON, &type) != 0) fail("VIDIOC_STREAMON");
  streaming_ = true;
}

V4l2Device::~V4l2Device() {
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(fd_.get(), VIDIOC_STREAMOFF, &type);  // fails harmlessly on an unplugged device
  }
  buffers_.clear();  // munmap before close, as the members' order also guarantees
}

void V4l2Device::fail(const std::string& step) const {
  const int error = errno;
  throw Error(ErrorKind::device, path_ + ": " + step + ": " + std::strerror(error));
}

void V4l2Device::negotiate_format(const V4l2Options& options) {
  const std::vector<V4l2Format> offered = enumerate_formats(fd_.get());
  const std::uint32_t fourcc = choose_fourcc(options.format, offered, path_);
  const auto format = std::find_if(offered.begin(), offered.end(),
                                   [&](const V4l2Format& f) { return f.fourcc == fourcc; });
  const FrameSize size = choose_size(*format, options.width, options.height);

  v4l2_format request{};
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.fmt.pix.pixelformat = fourcc;
  request.fmt.pix.width = static_cast<std::uint32_t>(size.width);
  request.fmt.pix.height = static_cast<std::uint32_t>(size.height);
  request.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_.get(), VIDIOC_S_FMT, &request) != 0) fail("VIDIOC_S_FMT");
  // The driver may adjust the size: take what it says, but never a different pixel format.
  if (request.fmt.pix.pixelformat != fourcc) {
    throw Error(ErrorKind::device, path_ + " replaced format " + fourcc_to_string(fourcc) + " by " +
                                       fourcc_to_string(request.fmt.pix.pixelformat));
  }
  fourcc_ = fourcc;
  width_ = static_cast<int>(request.fmt.pix.width);
  height_ = static_cast<int>(request.fmt.pix.height);
  bytes_per_line_ = static_cast<int>(request.fmt.pix.bytesperline);
  if (width_ <= 0 || height_ <= 0) {
    throw Error(ErrorKind::device, path_ + " reported an empty frame size");
  }
}

void V4l2Device::set_frame_rate(int fps) {
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1;
  parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(fps);
  // Not every driver can set the rate; the camera then runs at its own.
  if (xioctl(fd_.get(), VIDIOC_S_PARM, &parm) == 0 &&
      parm.parm.capture.timeperframe.numerator != 0) {
    fps_ = static_cast<int>(parm.parm.capture.timeperframe.denominator /
                            parm.parm.capture.timeperframe.numerator);
  } else {
    fps_ = fps;
  }
}

void V4l2Device::map_buffers(int count) {
  v4l2_requestbuffers request{};
  request.count = static_cast<std::uint32_t>(count);
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_.get(), VIDIOC_REQBUFS, &request) != 0) fail("VIDIOC_REQBUFS");
  if (request.count < 1) throw Error(ErrorKind::device, path_ + ": the driver granted no buffers");
  for (std::uint32_t index = 0; index < request.count; ++index) {
    v4l2_buffer buffer{};
    buffer.index = index;
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_.get(), VIDIOC_QUERYBUF, &buffer) != 0) fail("VIDIOC_QUERYBUF");
    MappedBuffer mapped(fd_.get(), buffer.length, static_cast<off_t>(buffer.m.offset));
    if (!mapped.valid()) fail("mmap");
    buffers_.push_back(std::move(mapped));
  }
}

void V4l2Device::queue(std::uint32_t index) {
  v4l2_buffer buffer{};
  buffer.index = index;
  buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buffer.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_.get(), VIDIOC_QBUF, &buffer) != 0) fail("VIDIOC_QBUF");
}

namespace {

// A dequeued buffer goes back to the driver when this leaves scope, on every path (including
// exceptions), so the driver never runs out of buffers.
class Requeue {
 public:
  Requeue(int fd, std::uint32_t index) : fd_(fd), index_(index) {}
  ~Requeue() {
    v4l2_buffer buffer{};
    buffer.index = index_;
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    xioctl(fd_, VIDIOC_QBUF, &buffer);  // a failure shows up at the next poll/DQBUF
  }
  Requeue(const Requeue&) = delete;
  Requeue& operator=(const Requeue&) = delete;

 private:
  int fd_;
  std::uint32_t index_;
};

}  // namespace

Capture V4l2Device::next_frames(int timeout_ms, int wake_fd) {
  pollfd fds[2] = {{fd_.get(), POLLIN, 0}, {wake_fd, POLLIN, 0}};
  int ready = 0;
  do {
    ready = ::poll(fds, 2, timeout_ms);
  } while (ready < 0 && errno == EINTR);
  if (ready < 0) fail("poll");
  Capture capture;
  if (fds[1].revents != 0) {
    capture.woken = true;
    return capture;
  }
  if (ready == 0) {
    throw Error(ErrorKind::device,
                path_ + ": no frame for " + std::to_string(timeout_ms) + " ms (camera stalled)");
  }

  // Drain everything the driver has finished; only the newest frame is worth decoding.
  std::optional<v4l2_buffer> newest;
  for (;;) {
    v4l2_buffer buffer{};
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_.get(), VIDIOC_DQBUF, &buffer) != 0) {
      // A frame already in hand is still good: deliver it; the error (ENODEV, EIO) comes back
      // at the next poll and ends the session then.
      if (errno == EAGAIN || newest) break;
      fail("VIDIOC_DQBUF");
    }
    if (buffer.index >= buffers_.size()) {
      throw Error(ErrorKind::device,
                  path_ + ": driver returned unknown buffer " + std::to_string(buffer.index));
    }
    if (newest) {
      Requeue older(fd_.get(), newest->index);
      ++capture.skipped;
    }
    newest = buffer;
  }
  if (!newest) {
    // Woken without a frame: vb2 signals errors (and unplugs) as POLLERR.
    if (fds[0].revents & (POLLERR | POLLHUP)) {
      throw Error(ErrorKind::device, path_ + ": device error (poll reported POLLERR)");
    }
    return capture;
  }

  const Requeue back(fd_.get(), newest->index);
  const std::span<const unsigned char> bytes = buffers_[newest->index].bytes(newest->bytesused);
  std::optional<std::string> defect;
  if (newest->flags & V4L2_BUF_FLAG_ERROR) {
    defect = "the driver flagged the frame as damaged";
  } else {
    defect = frame_defect(fourcc_, width_, height_, bytes_per_line_, bytes);
  }
  if (defect) {
    ++capture.refused;
    capture.refusal = std::move(*defect);
    return capture;
  }
  RawFrame frame;
  frame.bytes.assign(bytes.begin(), bytes.end());
  frame.fourcc = fourcc_;
  frame.width = width_;
  frame.height = height_;
  frame.bytes_per_line = bytes_per_line_;
  frame.captured_at = std::chrono::system_clock::now();
  capture.frame = std::move(frame);
  return capture;
}

}  // namespace shadescan
