#include "io/webp_decode.hpp"

#include <webp/decode.h>

#include <string>

#include "base/error.hpp"

namespace shadescan {
namespace {

const char* status_text(VP8StatusCode status) {
  switch (status) {
    case VP8_STATUS_OK:
      return "ok";
    case VP8_STATUS_OUT_OF_MEMORY:
      return "out of memory";
    case VP8_STATUS_INVALID_PARAM:
      return "invalid parameter";
    case VP8_STATUS_BITSTREAM_ERROR:
      return "bitstream error";
    case VP8_STATUS_UNSUPPORTED_FEATURE:
      return "unsupported feature";
    case VP8_STATUS_SUSPENDED:
      return "suspended";
    case VP8_STATUS_USER_ABORT:
      return "aborted";
    case VP8_STATUS_NOT_ENOUGH_DATA:
      return "not enough data";
  }
  return "unknown error";
}

[[noreturn]] void fail(const char* part, VP8StatusCode status) {
  if (status == VP8_STATUS_NOT_ENOUGH_DATA)
    throw Error(ErrorKind::bad_input,
                std::string("truncated webp file: the ") + part + " ends early");
  throw Error(ErrorKind::bad_input,
              std::string("damaged webp ") + part + ": " + status_text(status));
}

WebPBitstreamFeatures features(std::span<const unsigned char> bytes) {
  WebPBitstreamFeatures f{};
  const VP8StatusCode status = WebPGetFeatures(bytes.data(), bytes.size(), &f);
  if (status != VP8_STATUS_OK) fail("header", status);
  if (f.width <= 0 || f.height <= 0)
    throw Error(ErrorKind::bad_input, "damaged webp header: size " + std::to_string(f.width) + "x" +
                                          std::to_string(f.height));
  return f;
}

}  // namespace

ImageHeader webp_header(std::span<const unsigned char> bytes) {
  const WebPBitstreamFeatures f = features(bytes);
  return {"webp", f.width, f.height};
}

cv::Mat decode_webp(std::span<const unsigned char> bytes, std::int64_t max_pixels) {
  const WebPBitstreamFeatures f = features(bytes);
  check_image_size({"webp", f.width, f.height}, max_pixels);
  if (f.has_animation)
    throw Error(ErrorKind::bad_input, "animated webp: one picture per input, please");
  cv::Mat bgr(f.height, f.width, CV_8UC3);
  WebPDecoderConfig config;
  if (!WebPInitDecoderConfig(&config)) throw Error(ErrorKind::internal, "libwebp: version");
  config.output.colorspace = MODE_BGR;
  config.output.is_external_memory = 1;
  config.output.u.RGBA.rgba = bgr.data;
  config.output.u.RGBA.stride = static_cast<int>(bgr.step);
  config.output.u.RGBA.size = bgr.total() * bgr.elemSize();
  const VP8StatusCode status = WebPDecode(bytes.data(), bytes.size(), &config);
  WebPFreeDecBuffer(&config.output);  // external memory: frees nothing of ours
  if (status != VP8_STATUS_OK) fail("data", status);
  return bgr;
}

}  // namespace shadescan
