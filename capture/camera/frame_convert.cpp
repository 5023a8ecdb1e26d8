#include "capture/camera/frame_convert.hpp"

#include <linux/videodev2.h>

#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "base/error.hpp"
#include "capture/camera/frame_check.hpp"
#include "capture/camera/jpeg_huffman.hpp"
#include "io/jpeg_decode.hpp"

namespace shadescan {
namespace {

std::string fourcc_name(std::uint32_t fourcc) {
  std::string name(4, ' ');
  for (int i = 0; i < 4; ++i) name[i] = static_cast<char>((fourcc >> (8 * i)) & 0xFF);
  return name;
}

// The frame's own header must give the negotiated size: a damaged or hostile frame claiming
// 7000x7000 would otherwise make every frame cost 150 MB before anything could refuse it.
cv::Mat decode_mjpeg(const RawFrame& frame) {
  // 8192x8192: beyond every camera (8K video is 33 MP); a driver that negotiated more is refused
  // before 200 MB per frame are spent on it.
  constexpr std::int64_t max_camera_pixels = std::int64_t{8192} * 8192;
  if (std::int64_t{frame.width} * frame.height > max_camera_pixels)
    throw Error(ErrorKind::bad_input, "MJPEG stream of " + std::to_string(frame.width) + "x" +
                                          std::to_string(frame.height) +
                                          ": larger than any camera's");
  const std::vector<unsigned char> jpeg = with_standard_huffman_tables(frame.bytes);
  const ImageHeader header = jpeg_header(jpeg);
  if (header.width != frame.width || header.height != frame.height)
    throw Error(ErrorKind::bad_input, "MJPEG frame of " + std::to_string(header.width) + "x" +
                                          std::to_string(header.height) + " in a " +
                                          std::to_string(frame.width) + "x" +
                                          std::to_string(frame.height) + " stream");
  return decode_jpeg(jpeg, std::int64_t{frame.width} * frame.height);
}

}  // namespace

cv::Mat to_bgr(const RawFrame& frame) {
  if (const std::optional<std::string> defect =
          frame_defect(frame.fourcc, frame.width, frame.height, frame.bytes_per_line, frame.bytes))
    throw Error(ErrorKind::bad_input, *defect);
  // The Mat headers below only view the bytes; cvtColor writes a fresh image.
  auto* data = const_cast<unsigned char*>(frame.bytes.data());
  const std::size_t stride = frame_stride(frame.fourcc, frame.width, frame.bytes_per_line);
  cv::Mat bgr;
  try {
    switch (frame.fourcc) {
      case V4L2_PIX_FMT_YUYV:
        cv::cvtColor(cv::Mat(frame.height, frame.width, CV_8UC2, data, stride), bgr,
                     cv::COLOR_YUV2BGR_YUYV);
        return bgr;
      case V4L2_PIX_FMT_GREY:
        cv::cvtColor(cv::Mat(frame.height, frame.width, CV_8UC1, data, stride), bgr,
                     cv::COLOR_GRAY2BGR);
        return bgr;
      case V4L2_PIX_FMT_NV12:
        // Y rows then interleaved UV rows at the same stride, as copied out of libcamera's planes.
        cv::cvtColor(cv::Mat(frame.height * 3 / 2, frame.width, CV_8UC1, data, stride), bgr,
                     cv::COLOR_YUV2BGR_NV12);
        return bgr;
      case V4L2_PIX_FMT_BGR24:  // B,G,R in memory: libcamera's RGB888
      case V4L2_PIX_FMT_RGB24: {
        cv::Mat view(frame.height, frame.width, CV_8UC3, data, stride);
        if (frame.fourcc == V4L2_PIX_FMT_BGR24) return view.clone();
        cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
        return bgr;
      }
      case V4L2_PIX_FMT_MJPEG:
      case V4L2_PIX_FMT_JPEG:
        return decode_mjpeg(frame);
      default:
        throw Error(ErrorKind::bad_input, "unsupported pixel format " + fourcc_name(frame.fourcc));
    }
  } catch (const cv::Exception& e) {
    // frame_defect should have refused whatever OpenCV refuses; a frame is never a crash.
    throw Error(ErrorKind::bad_input, std::string("frame not convertible: ") + e.what());
  }
}

}  // namespace shadescan
