#include "capture/camera/v4l2_formats.hpp"

#include <linux/videodev2.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstring>

#include "base/error.hpp"

namespace shadescan {

int xioctl(int fd, unsigned long request, void* arg) {
  int rc = 0;
  do {
    rc = ::ioctl(fd, request, arg);
  } while (rc == -1 && errno == EINTR);
  return rc;
}

std::string fourcc_to_string(std::uint32_t fourcc) {
  std::string name;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((fourcc >> (8 * i)) & 0xFF);
    if (c != ' ' && c != '\0') name += c;
  }
  return name;
}

V4l2Identity query_identity(int fd, const std::string& path) {
  v4l2_capability cap{};
  if (xioctl(fd, VIDIOC_QUERYCAP, &cap) != 0) {
    throw Error(ErrorKind::device,
                path + " is not a V4L2 device (QUERYCAP: " + std::strerror(errno) + ")");
  }
  // device_caps describes this node; capabilities the whole physical device.
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  V4l2Identity identity;
  identity.driver = reinterpret_cast<const char*>(cap.driver);
  identity.card = reinterpret_cast<const char*>(cap.card);
  identity.bus_info = reinterpret_cast<const char*>(cap.bus_info);
  identity.capture = (caps & V4L2_CAP_VIDEO_CAPTURE) != 0;
  identity.streaming = (caps & V4L2_CAP_STREAMING) != 0;
  return identity;
}

std::vector<V4l2Format> enumerate_formats(int fd) {
  std::vector<V4l2Format> formats;
  for (std::uint32_t index = 0;; ++index) {
    v4l2_fmtdesc desc{};
    desc.index = index;
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd, VIDIOC_ENUM_FMT, &desc) != 0) break;
    V4l2Format format;
    format.fourcc = desc.pixelformat;
    format.description = reinterpret_cast<const char*>(desc.description);
    format.compressed = (desc.flags & V4L2_FMT_FLAG_COMPRESSED) != 0;
    for (std::uint32_t size_index = 0;; ++size_index) {
      v4l2_frmsizeenum size{};
      size.index = size_index;
      size.pixel_format = desc.pixelformat;
      if (xioctl(fd, VIDIOC_ENUM_FRAMESIZES, &size) != 0) break;
      if (size.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
        format.sizes.push_back(
            {static_cast<int>(size.discrete.width), static_cast<int>(size.discrete.height)});
        continue;
      }
      format.min_size = FrameSize{static_cast<int>(size.stepwise.min_width),
                                  static_cast<int>(size.stepwise.min_height)};
      format.max_size = FrameSize{static_cast<int>(size.stepwise.max_width),
                                  static_cast<int>(size.stepwise.max_height)};
      break;  // a stepwise range is the only entry
    }
    formats.push_back(std::move(format));
  }
  return formats;
}

}  // namespace shadescan
