#include "io/image_decode.hpp"

#include <algorithm>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <string_view>

#include "base/error.hpp"
#include "base/files.hpp"
#include "io/jpeg_decode.hpp"
#include "io/png_decode.hpp"
#include "io/webp_decode.hpp"

namespace shadescan {
namespace {

using Bytes = std::span<const unsigned char>;

// Enough for every header we read: JPEG puts its SOF after the APPn segments (EXIF, ICC), each at
// most 64 KiB, and a camera writes two or three.
constexpr std::size_t head_bytes = 256 * 1024;
// No compressed image is larger than its pixels stored raw at 8 bytes each (16-bit RGBA), plus
// room for metadata; and nothing is read beyond 1 GiB.
constexpr std::int64_t metadata_bytes = std::int64_t{16} << 20;
constexpr std::int64_t max_file_bytes = std::int64_t{1} << 30;

enum class Format { png, jpeg, webp };

bool starts_with(Bytes b, std::string_view magic) {
  return b.size() >= magic.size() && std::memcmp(b.data(), magic.data(), magic.size()) == 0;
}

[[noreturn]] void unsupported(const char* name) {
  throw Error(ErrorKind::bad_input, std::string("unsupported image format: ") + name +
                                        " (shadescan reads PNG, JPEG and WebP)");
}

Format format_of(Bytes b) {
  if (b.empty()) throw Error(ErrorKind::bad_input, "not an image: empty data");
  if (starts_with(b, "\x89PNG")) return Format::png;
  if (starts_with(b, "\xFF\xD8\xFF")) return Format::jpeg;
  if (starts_with(b, "RIFF") && b.size() >= 12 && std::memcmp(b.data() + 8, "WEBP", 4) == 0)
    return Format::webp;
  if (starts_with(b, "BM")) unsupported("BMP");
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '7') unsupported("PNM");
  if (starts_with(b, std::string_view("II*\0", 4)) || starts_with(b, std::string_view("MM\0*", 4)))
    unsupported("TIFF");
  if (starts_with(b, "GIF8")) unsupported("GIF");
  throw Error(ErrorKind::bad_input, "not an image: no PNG, JPEG or WebP signature");
}

}  // namespace

ImageHeader read_image_header(Bytes bytes) {
  switch (format_of(bytes)) {
    case Format::png:
      return png_header(bytes);
    case Format::jpeg:
      return jpeg_header(bytes);
    case Format::webp:
      return webp_header(bytes);
  }
  throw Error(ErrorKind::internal, "image format");
}

void check_image_size(const ImageHeader& h, std::int64_t max_pixels) {
  const std::int64_t pixels = std::int64_t{h.width} * h.height;
  if (pixels > max_pixels)
    throw Error(ErrorKind::bad_input, "image too large: " + std::to_string(h.width) + "x" +
                                          std::to_string(h.height) + " = " +
                                          std::to_string(pixels) + " pixels, the limit is " +
                                          std::to_string(max_pixels));
}

cv::Mat decode_image(Bytes bytes, std::int64_t max_pixels) {
  switch (format_of(bytes)) {
    case Format::png:
      return decode_png(bytes, max_pixels);
    case Format::jpeg:
      return decode_jpeg(bytes, max_pixels);
    case Format::webp:
      return decode_webp(bytes, max_pixels);
  }
  throw Error(ErrorKind::internal, "image format");
}

std::vector<unsigned char> read_image_file(const std::filesystem::path& path,
                                           std::int64_t max_pixels, bool follow_symlinks) {
  const std::int64_t max_bytes =
      std::min(max_file_bytes, std::max<std::int64_t>(0, max_pixels) * 8 + metadata_bytes);
  const auto check_head = [max_pixels](Bytes head, std::int64_t file_size) {
    ImageHeader h;
    try {
      h = read_image_header(head);
    } catch (const Error&) {
      // A header beyond the first bytes (huge metadata) is judged by the full decode; the size
      // bound below still holds.
      if (static_cast<std::int64_t>(head.size()) < file_size) return;
      throw;
    }
    check_image_size(h, max_pixels);
    const std::int64_t bound = std::int64_t{h.width} * h.height * 8 + metadata_bytes;
    if (file_size > bound)
      throw Error(ErrorKind::bad_input, "file of " + std::to_string(file_size) +
                                            " bytes is larger than any " + h.format + " of " +
                                            std::to_string(h.width) + "x" +
                                            std::to_string(h.height) + " pixels");
  };
  return read_regular_file(path, {.max_bytes = max_bytes,
                                  .follow_symlinks = follow_symlinks,
                                  .head_bytes = head_bytes,
                                  .check_head = check_head});
}

cv::Mat load_image(const std::filesystem::path& path, std::int64_t max_pixels) {
  const std::vector<unsigned char> bytes = read_image_file(path, max_pixels);
  try {
    return decode_image(bytes, max_pixels);
  } catch (const Error& e) {
    throw Error(e.kind(), path.string() + ": " + e.what());
  }
}

cv::Mat load_mask(const std::filesystem::path& path, std::int64_t max_pixels) {
  const cv::Mat bgr = load_image(path, max_pixels);
  cv::Mat grey, mask;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  // Masks saved as JPEG carry ringing around the edge: keep only clearly white pixels.
  cv::threshold(grey, mask, 127, 255, cv::THRESH_BINARY);
  return mask;
}

}  // namespace shadescan
