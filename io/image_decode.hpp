#pragma once
// Decoding input images safely, through the codec libraries themselves (libjpeg-turbo, libpng,
// libwebp): the size comes from the library's own header read and is bounded before any pixel is
// decoded, and a damaged or truncated file is refused rather than decoded into a half-grey
// picture. PNG, JPEG and WebP only: TIFF, BMP, PNM and the rest are refused by name, since no
// Debian library reads them as safely and no kiosk camera delivers them.

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

namespace shadescan {

struct ImageHeader {
  std::string format;  // "png", "jpeg", "webp"
  int width = 0;
  int height = 0;
};

// Throws Error(bad_input) when the bytes are not a supported image or the header is damaged.
ImageHeader read_image_header(std::span<const unsigned char> bytes);

// Throws Error(bad_input) "image too large: WxH = N pixels, the limit is M" when over.
void check_image_size(const ImageHeader& header, std::int64_t max_pixels);

// Header check (format, width * height <= max_pixels), then decode to 8-bit BGR; warnings of the
// decoder fail it. Throws Error(bad_input) with a message saying which check failed.
cv::Mat decode_image(std::span<const unsigned char> bytes, std::int64_t max_pixels);

// The bytes of an image file (regular files only, symlinks followed unless told not to). The
// header is read and checked against max_pixels from the first kilobytes, and a file larger than
// any image of its size is refused, before the rest is read. Throws Error(bad_input) naming the
// path.
std::vector<unsigned char> read_image_file(const std::filesystem::path& path,
                                           std::int64_t max_pixels, bool follow_symlinks = true);

// read_image_file, then decode_image.
cv::Mat load_image(const std::filesystem::path& path, std::int64_t max_pixels);

// As load_image, as one 8-bit channel: non-zero = object.
cv::Mat load_mask(const std::filesystem::path& path, std::int64_t max_pixels);

}  // namespace shadescan
