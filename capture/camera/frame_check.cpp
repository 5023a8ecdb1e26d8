#include "capture/camera/frame_check.hpp"

#include <linux/videodev2.h>

#include <cstddef>

namespace shadescan {
namespace {

bool is_jpeg(std::uint32_t fourcc) {
  return fourcc == V4L2_PIX_FMT_MJPEG || fourcc == V4L2_PIX_FMT_JPEG;
}

// Bytes of one row of pixels without padding; 0 for compressed formats.
std::uint64_t row_bytes(std::uint32_t fourcc, std::uint64_t width) {
  switch (fourcc) {
    case V4L2_PIX_FMT_YUYV:
      return width * 2;
    case V4L2_PIX_FMT_GREY:
    case V4L2_PIX_FMT_NV12:
      return width;
    case V4L2_PIX_FMT_BGR24:
    case V4L2_PIX_FMT_RGB24:
      return width * 3;
    default:
      return 0;
  }
}

// Rows in the buffer: NV12 has half as many chroma rows again.
std::uint64_t rows(std::uint32_t fourcc, std::uint64_t height) {
  return fourcc == V4L2_PIX_FMT_NV12 ? height * 3 / 2 : height;
}

}  // namespace

std::optional<std::string> frame_defect(std::uint32_t fourcc, int width, int height,
                                        int bytes_per_line, std::span<const unsigned char> bytes) {
  if (width <= 0 || height <= 0) return "frame without a size";
  std::uint64_t needed = 4;  // SOI + EOI
  if (!is_jpeg(fourcc)) {
    // The step to_bgr will use (frame_stride) must hold a row, or OpenCV reads past the buffer.
    const std::uint64_t row = row_bytes(fourcc, static_cast<std::uint64_t>(width));
    if (bytes_per_line < 0 ||
        (bytes_per_line > 0 && static_cast<std::uint64_t>(bytes_per_line) < row))
      return "bytes per line " + std::to_string(bytes_per_line) + " below the row's " +
             std::to_string(row) + " bytes";
    if (fourcc == V4L2_PIX_FMT_NV12 && (width % 2 != 0 || height % 2 != 0))
      return "NV12 frame of odd size " + std::to_string(width) + "x" + std::to_string(height);
    const auto stride = static_cast<std::uint64_t>(frame_stride(fourcc, width, bytes_per_line));
    needed = stride * (rows(fourcc, static_cast<std::uint64_t>(height)) - 1) + row;
  }
  if (bytes.size() < needed) {
    return "short frame: " + std::to_string(bytes.size()) + " of " + std::to_string(needed) +
           " bytes";
  }
  if (!is_jpeg(fourcc)) return std::nullopt;
  if (bytes[0] != 0xFF || bytes[1] != 0xD8) return "MJPEG frame without SOI marker";
  // Some UVC cameras pad the payload after EOI with zeros.
  std::size_t end = bytes.size();
  while (end > 2 && bytes[end - 1] == 0x00) --end;
  if (end < 4 || bytes[end - 2] != 0xFF || bytes[end - 1] != 0xD9) {
    return "MJPEG frame without EOI marker (truncated)";
  }
  return std::nullopt;
}

std::size_t frame_stride(std::uint32_t fourcc, int width, int bytes_per_line) {
  return bytes_per_line > 0
             ? static_cast<std::size_t>(bytes_per_line)
             : static_cast<std::size_t>(row_bytes(fourcc, static_cast<std::uint64_t>(width)));
}

}  // namespace shadescan
