// Camera raw frames (capture/camera), YUYV above all: frame_defect then to_bgr, as the V4L2 and
// libcamera sources call them. Input: a format byte (0-3 YUYV, 4 GREY, 5 NV12, 6 BGR24,
// 7 RGB24, modulo 8), then width, height and bytes_per_line as little-endian int16 (negative
// and odd values included: drivers report them), then the pixel bytes.
#include <linux/videodev2.h>

#include <cstddef>
#include <cstdint>

#include "base/error.hpp"
#include "capture/camera/frame_check.hpp"
#include "capture/camera/frame_convert.hpp"
#include "capture/camera/raw_frame.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadescan;
  static constexpr std::uint32_t formats[8] = {
      V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_YUYV,  V4L2_PIX_FMT_YUYV,  V4L2_PIX_FMT_YUYV,
      V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_NV12, V4L2_PIX_FMT_BGR24, V4L2_PIX_FMT_RGB24};
  fuzz::Reader in(data, size);
  RawFrame frame;
  frame.fourcc = formats[in.u8() % 8];
  frame.width = in.i16();
  frame.height = in.i16();
  frame.bytes_per_line = in.i16();
  const auto payload = in.rest();
  frame.bytes.assign(payload.begin(), payload.end());

  if (frame_defect(frame.fourcc, frame.width, frame.height, frame.bytes_per_line, frame.bytes))
    return 0;
  try {
    const cv::Mat bgr = to_bgr(frame);
    if (bgr.type() != CV_8UC3 || bgr.cols != frame.width || bgr.rows != frame.height)
      fuzz::fail("to_bgr gave no BGR image of the frame's size");
  } catch (const Error&) {
  }
  return 0;
}
