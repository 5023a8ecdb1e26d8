#include "io/jpeg_decode.hpp"

#include <turbojpeg.h>

#include <climits>
#include <string>

#include "base/error.hpp"

namespace shadescan {
namespace {

class Decompressor {
 public:
  Decompressor() : handle_(tjInitDecompress()) {
    if (!handle_) throw Error(ErrorKind::internal, "TurboJPEG: cannot create a decompressor");
  }
  ~Decompressor() { tjDestroy(handle_); }
  Decompressor(const Decompressor&) = delete;
  Decompressor& operator=(const Decompressor&) = delete;
  tjhandle get() const { return handle_; }
  std::string error() const { return tjGetErrorStr2(handle_); }

 private:
  tjhandle handle_;
};

struct JpegInfo {
  int width = 0;
  int height = 0;
  int colorspace = 0;
};

JpegInfo read_info(const Decompressor& tj, std::span<const unsigned char> bytes) {
  if (bytes.size() > static_cast<std::size_t>(ULONG_MAX))
    throw Error(ErrorKind::bad_input, "JPEG data too large");
  JpegInfo info;
  int subsampling = 0;
  if (tjDecompressHeader3(tj.get(), bytes.data(), static_cast<unsigned long>(bytes.size()),
                          &info.width, &info.height, &subsampling, &info.colorspace) != 0)
    throw Error(ErrorKind::bad_input, "damaged jpeg header: " + tj.error());
  if (info.width <= 0 || info.height <= 0)
    throw Error(ErrorKind::bad_input, "damaged jpeg header: size " + std::to_string(info.width) +
                                          "x" + std::to_string(info.height));
  return info;
}

// libjpeg's messages say what is wrong but not that the file is cut short in words our users
// (and tests) look for: name truncation plainly.
std::string describe(const std::string& message) {
  if (message.find("Premature end") != std::string::npos ||
      message.find("premature end") != std::string::npos)
    return "truncated jpeg file: " + message;
  return "damaged jpeg data: " + message;
}

}  // namespace

ImageHeader jpeg_header(std::span<const unsigned char> bytes) {
  const Decompressor tj;
  const JpegInfo info = read_info(tj, bytes);
  return {"jpeg", info.width, info.height};
}

cv::Mat decode_jpeg(std::span<const unsigned char> bytes, std::int64_t max_pixels,
                    int scale_denominator) {
  if (scale_denominator != 1 && scale_denominator != 2 && scale_denominator != 4 &&
      scale_denominator != 8)
    throw Error(ErrorKind::internal, "JPEG scale 1/" + std::to_string(scale_denominator));
  const Decompressor tj;
  const JpegInfo info = read_info(tj, bytes);
  check_image_size({"jpeg", info.width, info.height}, max_pixels);
  if (info.colorspace == TJCS_CMYK || info.colorspace == TJCS_YCCK)
    throw Error(ErrorKind::bad_input, "CMYK jpeg: not a camera picture, convert it to RGB");
  const tjscalingfactor scale{1, scale_denominator};
  const int width = TJSCALED(info.width, scale);
  const int height = TJSCALED(info.height, scale);
  cv::Mat bgr(height, width, CV_8UC3);
  if (tjDecompress2(tj.get(), bytes.data(), static_cast<unsigned long>(bytes.size()), bgr.data,
                    width, static_cast<int>(bgr.step), height, TJPF_BGR,
                    TJFLAG_STOPONWARNING | TJFLAG_LIMITSCANS) != 0)
    throw Error(ErrorKind::bad_input, describe(tj.error()));
  return bgr;
}

}  // namespace shadescan
