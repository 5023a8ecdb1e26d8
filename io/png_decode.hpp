#pragma once
// PNG through libpng: the size from its IHDR read, then the whole file decoded to 8-bit BGR and
// checked to its IEND, so that a file cut short anywhere is refused, never half-decoded.

#include <cstdint>
#include <opencv2/core.hpp>
#include <span>

#include "io/image_decode.hpp"

namespace shadescan {

// Throws Error(bad_input) when the bytes hold no readable PNG header.
ImageHeader png_header(std::span<const unsigned char> bytes);

// 8-bit BGR: palette, grey and 16-bit expanded or reduced, alpha dropped. Throws Error(bad_input)
// over max_pixels (from the header, before any pixel is inflated), damaged or truncated.
cv::Mat decode_png(std::span<const unsigned char> bytes, std::int64_t max_pixels);

}  // namespace shadescan
