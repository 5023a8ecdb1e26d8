// Camera MJPEG frames (capture/camera): frame_defect, the standard Huffman tables UVC frames
// omit, then to_bgr as the camera sources call them (to_bgr only for a frame without a defect).
// Input: one flag byte, then the frame. Flag bit 0 set: the stream's negotiated size follows as
// two little-endian uint16 (width, height), so frames disagreeing with their stream are tried;
// clear: the stream size is the frame's own header size (as a well-behaved camera sends), or
// 640x480 when that does not parse. Bit 1 picks V4L2_PIX_FMT_JPEG over MJPEG.
#include <linux/videodev2.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "capture/camera/frame_check.hpp"
#include "capture/camera/frame_convert.hpp"
#include "capture/camera/jpeg_huffman.hpp"
#include "capture/camera/raw_frame.hpp"
#include "fuzz_support.hpp"
#include "io/jpeg_decode.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadescan;
  fuzz::Reader in(data, size);
  const std::uint8_t flags = in.u8();
  int width = 640;
  int height = 480;
  if (flags & 1) {
    width = in.u16();
    height = in.u16();
  }
  const auto payload = in.rest();

  RawFrame frame;
  frame.bytes.assign(payload.begin(), payload.end());
  frame.fourcc = (flags & 2) ? V4L2_PIX_FMT_JPEG : V4L2_PIX_FMT_MJPEG;

  const bool tables = has_huffman_tables(frame.bytes);
  const std::vector<unsigned char> with = with_standard_huffman_tables(frame.bytes);
  if (tables && with != frame.bytes) fuzz::fail("tables inserted into a frame that has them");
  if (with != frame.bytes && with.size() != frame.bytes.size() + 420)
    fuzz::fail("with_standard_huffman_tables changed more than one DHT segment");
  if (!(flags & 1)) {
    try {
      const ImageHeader h = jpeg_header(with);
      width = h.width;
      height = h.height;
    } catch (const Error&) {
    }
  }
  frame.width = width;
  frame.height = height;

  if (const auto defect = frame_defect(frame.fourcc, frame.width, frame.height, 0, frame.bytes)) {
    fuzz::note("defect: " + *defect);
    return 0;
  }
  try {
    const cv::Mat bgr = to_bgr(frame);
    if (bgr.type() != CV_8UC3 || bgr.cols != frame.width || bgr.rows != frame.height)
      fuzz::fail("to_bgr gave no BGR image of the stream's size");
    fuzz::note("converted " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
  } catch (const Error& e) {
    fuzz::note(std::string("refused: ") + e.what());
  }
  return 0;
}
