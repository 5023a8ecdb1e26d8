// Mask reading (io/image_decode.hpp load_mask): the input is a mask file, read from disk as the
// CLI's --mask does, through read_image_file's header and size checks. A mask that loads is one
// 8-bit channel holding only 0 and 255.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>

#include "base/error.hpp"
#include "fuzz_support.hpp"
#include "io/image_decode.hpp"

namespace {
// 256x256: masks the size of the seeds and larger, without slowing every run down.
constexpr std::int64_t max_pixels = std::int64_t{1} << 16;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadescan;
  const auto path = fuzz::scratch_file("mask.png", std::span<const unsigned char>(data, size));
  try {
    const cv::Mat mask = load_mask(path, max_pixels);
    if (mask.empty() || mask.type() != CV_8UC1) fuzz::fail("load_mask gave no 8-bit mask");
    const int set = cv::countNonZero(mask);
    const int full = cv::countNonZero(mask == 255);
    if (set != full) fuzz::fail("mask holds values other than 0 and 255");
    fuzz::note("mask of " + std::to_string(set) + " object pixels");
  } catch (const Error& e) {
    fuzz::note(std::string("refused: ") + e.what());
  }
  return 0;
}
