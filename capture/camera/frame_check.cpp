#include "capture/camera/frame_check.hpp"

#include <linux/videodev2.h>

#include <cstddef>

namespace shadescan {
namespace {

std::size_t minimum_bytes(std::uint32_t fourcc, int width, int height, int bytes_per_line) {
  const auto w = static_cast<std::size_t>(width);
  const auto h = static_cast<std::size_t>(height);
  const auto stride = static_cast<std::size_t>(bytes_per_line);
  switch (fourcc) {
    case V4L2_PIX_FMT_YUYV:
      return (stride > w * 2 ? stride : w * 2) * (h - 1) + w * 2;
    case V4L2_PIX_FMT_GREY:
      return (stride > w ? stride : w) * (h - 1) + w;
    case V4L2_PIX_FMT_NV12:
      return (stride > w ? stride : w) * (h * 3 / 2 - 1) + w;
    case V4L2_PIX_FMT_BGR24:
    case V4L2_PIX_FMT_RGB24:
      return (stride > w * 3 ? stride : w * 3) * (h - 1) + w * 3;
    default:
      return 4;  // SOI + EOI
  }
}

}  // namespace

std::optional<std::string> frame_defect(std::uint32_t fourcc, int width, int height,
                                        int bytes_per_line, std::span<const unsigned char> bytes) {
  if (width <= 0 || height <= 0) return "frame without a size";
  const std::size_t needed = minimum_bytes(fourcc, width, height, bytes_per_line);
  if (bytes.size() < needed) {
    return "short frame: " + std::to_string(bytes.size()) + " of " + std::to_string(needed) +
           " bytes";
  }
  if (fourcc != V4L2_PIX_FMT_MJPEG && fourcc != V4L2_PIX_FMT_JPEG) return std::nullopt;
  if (bytes[0] != 0xFF || bytes[1] != 0xD8) return "MJPEG frame without SOI marker";
  // Some UVC cameras pad the payload after EOI with zeros.
  std::size_t end = bytes.size();
  while (end > 2 && bytes[end - 1] == 0x00) --end;
  if (end < 4 || bytes[end - 2] != 0xFF || bytes[end - 1] != 0xD9) {
    return "MJPEG frame without EOI marker (truncated)";
  }
  return std::nullopt;
}

}  // namespace shadescan
