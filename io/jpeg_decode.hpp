#pragma once
// JPEG through TurboJPEG (libjpeg-turbo): the size from its own header read, then a decode in
// which every libjpeg warning is an error and progressive scans are limited. libjpeg only warns
// about a truncated file (it pads the rest with grey) and about a bogus progression (a repeated
// scan that can cost a minute of CPU), so accepting warnings would publish damaged frames.

#include <cstdint>
#include <opencv2/core.hpp>
#include <span>

#include "io/image_decode.hpp"

namespace shadescan {

// Throws Error(bad_input) when the bytes hold no readable JPEG header.
ImageHeader jpeg_header(std::span<const unsigned char> bytes);

// 8-bit BGR, scaled by 1/`scale_denominator` (1, 2, 4 or 8: libjpeg's DCT scaling, cheaper than
// decoding in full and resizing). Throws Error(bad_input) naming the problem: over max_pixels
// (checked from the header, before decompression), damaged, truncated, too many scans.
cv::Mat decode_jpeg(std::span<const unsigned char> bytes, std::int64_t max_pixels,
                    int scale_denominator = 1);

}  // namespace shadescan
