#pragma once
// WebP through libwebp: the size from WebPGetFeatures, then one decode straight into BGR.
// Animated WebP is refused: a frame source delivers one picture per input.

#include <cstdint>
#include <opencv2/core.hpp>
#include <span>

#include "io/image_decode.hpp"

namespace shadescan {

// Throws Error(bad_input) when the bytes hold no readable WebP header.
ImageHeader webp_header(std::span<const unsigned char> bytes);

// 8-bit BGR (alpha dropped). Throws Error(bad_input): over max_pixels (from the header),
// animated, damaged or truncated.
cv::Mat decode_webp(std::span<const unsigned char> bytes, std::int64_t max_pixels);

}  // namespace shadescan
