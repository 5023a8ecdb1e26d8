#pragma once
// What a V4L2 node says about itself: QUERYCAP, ENUM_FMT and ENUM_FRAMESIZES, shared by format
// negotiation and `shadescan devices`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace shadescan {

struct FrameSize {
  int width = 0;
  int height = 0;
};

struct V4l2Format {
  std::uint32_t fourcc = 0;
  std::string description;
  bool compressed = false;
  std::vector<FrameSize> sizes;       // discrete sizes
  std::optional<FrameSize> min_size;  // stepwise/continuous range, when the driver has one
  std::optional<FrameSize> max_size;
};

struct V4l2Identity {
  std::string driver;
  std::string card;
  std::string bus_info;
  bool capture = false;    // V4L2_CAP_VIDEO_CAPTURE on this node
  bool streaming = false;  // V4L2_CAP_STREAMING
};

// ioctl that retries EINTR; -1 with errno otherwise.
int xioctl(int fd, unsigned long request, void* arg);

// Throws Error(device) when the node does not answer QUERYCAP (not a V4L2 device).
V4l2Identity query_identity(int fd, const std::string& path);
std::vector<V4l2Format> enumerate_formats(int fd);

std::string fourcc_to_string(std::uint32_t fourcc);

}  // namespace shadescan
