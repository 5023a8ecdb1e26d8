// Camera raw frames (capture/camera), YUYV above all: frame_defect then to_bgr, as the V4L2 and
// libcamera sources call them. Input: a format byte (0-3 YUYV, 4 GREY, 5 NV12, 6 BGR24,
// 7 RGB24, modulo 8), then width, height and bytes_per_line as little-endian int16 (negative
// and odd values included: drivers report them), then the pixel bytes.
#include <linux/videodev2.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "base/error.hpp"
#include "capture/camera/frame_check.hpp"
#include "capture/camera/frame_convert.hpp"
#include "capture/camera/raw_frame.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadescan;
  static constexpr std::uint32_t formats[8] = {
      V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_YUYV,  V4L2_PIX_FMT_YUYV,
      V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_NV12, V4L2_PIX_FMT_BGR24, V4L2_PIX_FMT_RGB24};
  fuzz::Reader in(data, size);
  RawFrame frame;
  frame.fourcc = formats[in.u8() % 8];
  frame.width = in.i16();
  frame.height = in.i16();
  frame.bytes_per_line = in.i16();
  const auto payload = in.rest();
  frame.bytes.assign(payload.begin(), payload.end());

  if (const auto defect = frame_defect(frame.fourcc, frame.width, frame.height,
                                       frame.bytes_per_line, frame.bytes)) {
    fuzz::note("defect: " + *defect);
    return 0;
  }
  // What to_bgr will read (OpenCV is not instrumented, so ASan would not see it read beyond the
  // buffer): every row at the stride it uses, the last row only as far as its pixels go.
  const auto width = static_cast<std::size_t>(frame.width);
  std::size_t row = width * 2;  // YUYV
  std::size_t rows = static_cast<std::size_t>(frame.height);
  if (frame.fourcc == V4L2_PIX_FMT_GREY) row = width;
  if (frame.fourcc == V4L2_PIX_FMT_NV12) row = width, rows = rows * 3 / 2;
  if (frame.fourcc == V4L2_PIX_FMT_BGR24 || frame.fourcc == V4L2_PIX_FMT_RGB24) row = width * 3;
  const std::size_t stride =
      frame.bytes_per_line > 0 ? static_cast<std::size_t>(frame.bytes_per_line) : row;
  if (rows > 0 && stride >= row && stride * (rows - 1) + row > frame.bytes.size())
    fuzz::fail("frame_defect passed a frame of " + std::to_string(frame.bytes.size()) +
               " bytes that to_bgr reads " + std::to_string(stride * (rows - 1) + row) + " of");
  try {
    const cv::Mat bgr = to_bgr(frame);
    if (bgr.type() != CV_8UC3 || bgr.cols != frame.width || bgr.rows != frame.height)
      fuzz::fail("to_bgr gave no BGR image of the frame's size");
    fuzz::note("converted " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
  } catch (const Error& e) {
    fuzz::note(std::string("refused: ") + e.what());
  }
  return 0;
}
