// Image decoding (io/image_decode.hpp): the whole input is an image file's bytes. The header
// read, the size check and the decode must refuse anything damaged with shadescan::Error, and a
// decoded image must be 8-bit BGR of the size its header gave.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "base/error.hpp"
#include "fuzz_support.hpp"
#include "io/image_decode.hpp"

namespace {
// 1 MP bounds what a small input may make the decoders allocate (a PNG of zeros inflates 1000:1).
constexpr std::int64_t max_pixels = std::int64_t{1} << 20;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadescan;
  const std::span<const unsigned char> bytes(data, size);
  std::optional<ImageHeader> header;
  try {
    header = read_image_header(bytes);
    check_image_size(*header, max_pixels);
  } catch (const Error&) {
    header.reset();
  }
  try {
    const cv::Mat bgr = decode_image(bytes, max_pixels);
    if (bgr.empty() || bgr.type() != CV_8UC3) fuzz::fail("decode_image gave no 8-bit BGR image");
    if (!header) fuzz::fail("decode_image accepted what read_image_header refused");
    if (bgr.cols != header->width || bgr.rows != header->height)
      fuzz::fail("decoded size differs from the header's");
    fuzz::note("decoded " + header->format + " " + std::to_string(bgr.cols) + "x" +
               std::to_string(bgr.rows));
  } catch (const Error& e) {
    fuzz::note(std::string("refused: ") + e.what());
  }
  return 0;
}
