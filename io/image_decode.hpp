#pragma once
// Decoding input images safely: the size is read from the header and bounded before any pixel is
// decoded, and a truncated file is refused rather than decoded into a half-grey picture.

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <span>
#include <string>

namespace shadescan {

struct ImageHeader {
  std::string format;  // "png", "jpeg", "bmp", "pnm", "tiff", "webp"
  int width = 0;
  int height = 0;
};

// Throws Error(bad_input) when the bytes are not a supported image or the header is damaged.
ImageHeader read_image_header(std::span<const unsigned char> bytes);

// Header check (format, width * height <= max_pixels, complete file), then decode to 8-bit BGR.
// Throws Error(bad_input) with a message saying which check failed.
cv::Mat decode_image(std::span<const unsigned char> bytes, std::int64_t max_pixels);

// Reads a file (regular files only) and decodes it as decode_image does.
cv::Mat load_image(const std::filesystem::path& path, std::int64_t max_pixels);

// As load_image, as one 8-bit channel: non-zero = object.
cv::Mat load_mask(const std::filesystem::path& path, std::int64_t max_pixels);

}  // namespace shadescan
