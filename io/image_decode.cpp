// Safe image decoding. Every size is read from the header by our own small parsers before
// OpenCV sees a byte: OpenCV 4.6 only honours OPENCV_IO_MAX_IMAGE_PIXELS when it is set before
// the process starts, so a 60 MP file would otherwise be decoded in full before we could refuse
// it. Formats OpenCV could decode but we do not parse (EXR, HDR, JPEG 2000, Sun raster, ...) are
// refused on purpose: each one is a decoder exposed to camera and kiosk input.
#include "io/image_decode.hpp"

#include <cctype>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>
#include <utility>
#include <vector>

#include "base/error.hpp"
#include "base/files.hpp"

namespace shadescan {
namespace {

using Bytes = std::span<const unsigned char>;

// Files larger than this are refused unread: no supported camera frame comes near it.
constexpr std::int64_t max_file_bytes = std::int64_t{1} << 30;

[[noreturn]] void not_an_image(const std::string& why) {
  throw Error(ErrorKind::bad_input, "not an image: " + why);
}

[[noreturn]] void damaged(const std::string& format, const std::string& why) {
  throw Error(ErrorKind::bad_input, "damaged " + format + " header: " + why);
}

[[noreturn]] void truncated(const std::string& format, const std::string& why) {
  throw Error(ErrorKind::bad_input, "truncated " + format + " file: " + why);
}

bool starts_with(Bytes b, std::string_view magic) {
  return b.size() >= magic.size() && std::memcmp(b.data(), magic.data(), magic.size()) == 0;
}

// Bounds-checked integer reads; a header cut short is damaged, not an out-of-bounds read.
struct Reader {
  Bytes b;
  std::string format;

  void need(std::size_t at, std::size_t n) const {
    if (at > b.size() || b.size() - at < n) damaged(format, "ends inside the header");
  }
  std::uint32_t u8(std::size_t at) const {
    need(at, 1);
    return b[at];
  }
  std::uint32_t be16(std::size_t at) const {
    need(at, 2);
    return std::uint32_t{b[at]} << 8 | b[at + 1];
  }
  std::uint32_t le16(std::size_t at) const {
    need(at, 2);
    return std::uint32_t{b[at + 1]} << 8 | b[at];
  }
  std::uint32_t be32(std::size_t at) const { return be16(at) << 16 | be16(at + 2); }
  std::uint32_t le32(std::size_t at) const { return le16(at + 2) << 16 | le16(at); }
  std::uint32_t le24(std::size_t at) const { return u8(at + 2) << 16 | le16(at); }
};

ImageHeader checked(std::string format, std::int64_t width, std::int64_t height) {
  if (width <= 0 || height <= 0 || width > INT32_MAX || height > INT32_MAX)
    damaged(format, "size " + std::to_string(width) + "x" + std::to_string(height));
  return {std::move(format), static_cast<int>(width), static_cast<int>(height)};
}

// PNG: the first chunk must be IHDR (PNG spec 5.6), width and height big-endian.
ImageHeader png_header(Bytes b) {
  Reader r{b, "png"};
  r.need(8, 25);
  if (r.be32(8) != 13 || std::memcmp(b.data() + 12, "IHDR", 4) != 0)
    damaged("png", "first chunk is not IHDR");
  return checked("png", r.be32(16), r.be32(20));
}

bool is_jpeg_sof(std::uint32_t marker) {
  // SOF0..SOF15 share the C0..CF range with DHT (C4), JPG (C8) and DAC (CC).
  return marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
}

ImageHeader jpeg_header(Bytes b) {
  Reader r{b, "jpeg"};
  std::size_t at = 2;
  for (;;) {
    if (r.u8(at) != 0xFF) damaged("jpeg", "no marker at byte " + std::to_string(at));
    while (r.u8(at) == 0xFF) ++at;  // fill bytes may pad any marker
    const std::uint32_t marker = r.u8(at++);
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length field
    if (marker == 0xD9 || marker == 0xDA) damaged("jpeg", "no frame header before the scan");
    const std::uint32_t length = r.be16(at);
    if (length < 2) damaged("jpeg", "segment length below 2");
    if (is_jpeg_sof(marker)) {
      // Height 0 means "defined later by a DNL marker": no size to bound, so refuse it.
      return checked("jpeg", r.be16(at + 5), r.be16(at + 3));
    }
    at += length;
  }
}

ImageHeader bmp_header(Bytes b) {
  Reader r{b, "bmp"};
  const std::uint32_t dib_size = r.le32(14);
  if (dib_size == 12) return checked("bmp", r.le16(18), r.le16(20));  // OS/2 BITMAPCOREHEADER
  if (dib_size < 40) damaged("bmp", "unknown DIB header of " + std::to_string(dib_size) + " bytes");
  const auto width = static_cast<std::int32_t>(r.le32(18));
  // A negative height marks a top-down bitmap.
  const auto height = static_cast<std::int32_t>(r.le32(22));
  return checked("bmp", width, height == INT32_MIN ? 0 : std::abs(height));
}

// The whitespace- and comment-separated header fields of a PNM file (Netpbm's pnm(5)).
struct PnmFields {
  std::int64_t width = 0, height = 0, maxval = 1;
  std::size_t data_offset = 0;  // first raster byte, for the binary variants
};

PnmFields pnm_fields(Bytes b) {
  const char kind = static_cast<char>(b[1]);
  const int count = (kind == '1' || kind == '4') ? 2 : 3;
  std::int64_t values[3] = {0, 0, 1};
  std::size_t at = 2;
  for (int i = 0; i < count; ++i) {
    for (;;) {  // skip whitespace and '#' comments up to the end of their line
      if (at >= b.size()) damaged("pnm", "ends inside the header");
      if (b[at] == '#') {
        while (at < b.size() && b[at] != '\n' && b[at] != '\r') ++at;
      } else if (std::isspace(b[at])) {
        ++at;
      } else {
        break;
      }
    }
    if (!std::isdigit(b[at])) damaged("pnm", "header field is not a number");
    std::int64_t v = 0;
    while (at < b.size() && std::isdigit(b[at])) {
      v = v * 10 + (b[at++] - '0');
      if (v > INT32_MAX) damaged("pnm", "header number too large");
    }
    values[i] = v;
  }
  if (count == 3 && (values[2] < 1 || values[2] > 65535)) damaged("pnm", "maxval out of range");
  // Exactly one whitespace byte separates the header from a binary raster.
  if (at >= b.size() || !std::isspace(b[at])) damaged("pnm", "no whitespace after the header");
  return {values[0], values[1], values[2], at + 1};
}

ImageHeader pnm_header(Bytes b) {
  const PnmFields f = pnm_fields(b);
  return checked("pnm", f.width, f.height);
}

// The first IFD of a TIFF file (TIFF 6.0 section 2): 12-byte entries of tag, type, count and a
// 4-byte field that holds the values when they fit and their offset otherwise.
struct TiffIfd {
  Reader r;
  bool little;
  std::size_t at;

  explicit TiffIfd(Bytes b) : r{b, "tiff"}, little(b[0] == 'I'), at(u32(4)) {}
  std::uint32_t u16(std::size_t pos) const { return little ? r.le16(pos) : r.be16(pos); }
  std::uint32_t u32(std::size_t pos) const { return little ? r.le32(pos) : r.be32(pos); }

  // The SHORT or LONG values of `tag`, or none when the IFD lacks it.
  std::vector<std::uint32_t> values(std::uint32_t tag) const {
    const std::uint32_t entries = u16(at);
    for (std::uint32_t i = 0; i < entries; ++i) {
      const std::size_t entry = at + 2 + 12 * std::size_t{i};
      if (u16(entry) != tag) continue;
      const std::uint32_t type = u16(entry + 2), count = u32(entry + 4);
      if (type != 3 && type != 4)
        damaged("tiff", "tag " + std::to_string(tag) + " of type " + std::to_string(type));
      const std::size_t size = type == 3 ? 2 : 4;
      const std::size_t first = count * size <= 4 ? entry + 8 : u32(entry + 8);
      r.need(first, count * size);  // bounds the allocation below by the file size
      std::vector<std::uint32_t> out(count);
      for (std::uint32_t k = 0; k < count; ++k)
        out[k] = type == 3 ? u16(first + 2 * k) : u32(first + 4 * k);
      return out;
    }
    return {};
  }
};

ImageHeader tiff_header(Bytes b) {
  const TiffIfd ifd(b);
  const auto width = ifd.values(256), height = ifd.values(257);  // ImageWidth, ImageLength
  if (width.size() != 1 || height.size() != 1)
    damaged("tiff", "first IFD has no single ImageWidth/ImageLength");
  return checked("tiff", width[0], height[0]);
}

ImageHeader webp_header(Bytes b) {
  Reader r{b, "webp"};
  r.need(12, 8);
  const std::string_view chunk(reinterpret_cast<const char*>(b.data()) + 12, 4);
  if (chunk == "VP8 ") {
    // Lossy key frame (RFC 6386 9.1): 3-byte frame tag, start code, 14-bit sizes.
    r.need(23, 7);
    if (b[23] != 0x9D || b[24] != 0x01 || b[25] != 0x2A) damaged("webp", "bad VP8 start code");
    return checked("webp", r.le16(26) & 0x3FFF, r.le16(28) & 0x3FFF);
  }
  if (chunk == "VP8L") {
    // Lossless: signature 0x2F, then width-1 and height-1 as 14-bit fields.
    if (r.u8(20) != 0x2F) damaged("webp", "bad VP8L signature");
    const std::uint32_t bits = r.le32(21);
    return checked("webp", (bits & 0x3FFF) + 1, ((bits >> 14) & 0x3FFF) + 1);
  }
  if (chunk == "VP8X") {
    // Extended: flags, reserved, then canvas width-1 and height-1 as 24-bit fields.
    return checked("webp", std::int64_t{r.le24(24)} + 1, std::int64_t{r.le24(27)} + 1);
  }
  damaged("webp", "unknown first chunk");
}

// --- completeness: refuse a file cut short rather than decode it half grey ---

void check_png_complete(Bytes b) {
  Reader r{b, "png"};
  std::size_t at = 8;
  for (;;) {
    if (b.size() - at < 12) truncated("png", "no IEND chunk");
    const std::uint32_t length = r.be32(at);
    if (length > 0x7FFFFFFF) damaged("png", "chunk length over 2^31");  // PNG spec 5.3
    if (b.size() - at - 12 < length) truncated("png", "chunk runs past the end of the file");
    if (std::memcmp(b.data() + at + 4, "IEND", 4) == 0) return;
    at += 12 + std::size_t{length};
  }
}

void check_jpeg_complete(Bytes b) {
  std::size_t end = b.size();
  while (end > 0 && b[end - 1] == 0) --end;  // some encoders pad to a block size with zeros
  if (end < 4 || b[end - 2] != 0xFF || b[end - 1] != 0xD9) truncated("jpeg", "no EOI marker");
}

void check_bmp_complete(Bytes b, const ImageHeader& h) {
  Reader r{b, "bmp"};
  const std::uint32_t dib_size = r.le32(14);
  const std::uint32_t bits = dib_size == 12 ? r.le16(24) : r.le16(28);
  const std::uint32_t compression = dib_size == 12 ? 0 : r.le32(30);
  if (compression != 0 && compression != 3) return;  // RLE and embedded JPEG/PNG: size unknown
  const std::int64_t stride = (std::int64_t{h.width} * bits + 31) / 32 * 4;  // rows pad to 4
  const std::int64_t need = std::int64_t{r.le32(10)} + stride * h.height;
  if (static_cast<std::int64_t>(b.size()) < need)
    truncated("bmp",
              std::to_string(b.size()) + " bytes, the header implies " + std::to_string(need));
}

void check_pnm_complete(Bytes b) {
  const char kind = static_cast<char>(b[1]);
  if (kind < '4') return;  // plain (ASCII) variants: no cheap size
  const PnmFields f = pnm_fields(b);
  const std::int64_t sample = f.maxval > 255 ? 2 : 1;
  const std::int64_t row = kind == '4'   ? (f.width + 7) / 8
                           : kind == '5' ? f.width * sample
                                         : f.width * sample * 3;
  const std::int64_t need = static_cast<std::int64_t>(f.data_offset) + row * f.height;
  if (static_cast<std::int64_t>(b.size()) < need)
    truncated("pnm",
              std::to_string(b.size()) + " bytes, the header implies " + std::to_string(need));
}

void check_webp_complete(Bytes b) {
  const std::int64_t need = std::int64_t{Reader{b, "webp"}.le32(4)} + 8;  // RIFF size excludes 8
  if (static_cast<std::int64_t>(b.size()) < need)
    truncated("webp",
              std::to_string(b.size()) + " bytes, the RIFF header implies " + std::to_string(need));
}

void check_tiff_complete(Bytes b) {
  const TiffIfd ifd(b);
  // Strips (StripOffsets, StripByteCounts) or tiles (TileOffsets, TileByteCounts).
  for (const auto& [offsets_tag, counts_tag] : {std::pair{273u, 279u}, std::pair{324u, 325u}}) {
    const auto offsets = ifd.values(offsets_tag), counts = ifd.values(counts_tag);
    if (offsets.size() != counts.size()) continue;  // malformed: leave the verdict to libtiff
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const std::uint64_t end = std::uint64_t{offsets[i]} + counts[i];
      if (end > b.size())
        truncated("tiff", std::to_string(b.size()) + " bytes, a strip or tile ends at " +
                              std::to_string(end));
    }
  }
}

void check_complete(Bytes b, const ImageHeader& h) {
  if (h.format == "png") check_png_complete(b);
  if (h.format == "jpeg") check_jpeg_complete(b);
  if (h.format == "bmp") check_bmp_complete(b, h);
  if (h.format == "pnm") check_pnm_complete(b);
  if (h.format == "webp") check_webp_complete(b);
  if (h.format == "tiff") check_tiff_complete(b);
}

cv::Mat decode_checked(Bytes bytes, std::int64_t max_pixels, int imread_flags) {
  const ImageHeader h = read_image_header(bytes);
  const std::int64_t pixels = std::int64_t{h.width} * h.height;
  if (pixels > max_pixels)
    throw Error(ErrorKind::bad_input, "image too large: " + std::to_string(h.width) + "x" +
                                          std::to_string(h.height) + " = " +
                                          std::to_string(pixels) + " pixels, the limit is " +
                                          std::to_string(max_pixels));
  check_complete(bytes, h);
  if (bytes.size() > static_cast<std::size_t>(INT_MAX))  // cv::Mat counts columns in an int
    throw Error(ErrorKind::bad_input, "image data over 2 GiB");
  cv::Mat decoded;
  try {
    // imdecode does not modify its input; the Mat header only wraps the caller's bytes.
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U,
                      const_cast<unsigned char*>(bytes.data()));
    decoded = cv::imdecode(raw, imread_flags);
  } catch (const cv::Exception& e) {
    throw Error(ErrorKind::bad_input, "cannot decode " + h.format + ": " + e.what());
  }
  if (decoded.empty()) throw Error(ErrorKind::bad_input, "cannot decode " + h.format + " data");
  // A header we parsed differently from the decoder must still not exceed the bound.
  if (static_cast<std::int64_t>(decoded.total()) > max_pixels)
    throw Error(ErrorKind::bad_input,
                "decoded image exceeds " + std::to_string(max_pixels) + " pixels");
  return decoded;
}

cv::Mat load_checked(const std::filesystem::path& path, std::int64_t max_pixels, int flags) {
  const std::vector<unsigned char> bytes = read_regular_file(path, {.max_bytes = max_file_bytes});
  try {
    return decode_checked(bytes, max_pixels, flags);
  } catch (const Error& e) {
    throw Error(e.kind(), path.string() + ": " + e.what());
  }
}

}  // namespace

ImageHeader read_image_header(std::span<const unsigned char> bytes) {
  if (bytes.empty()) not_an_image("empty data");
  if (starts_with(bytes, "\x89PNG\r\n\x1a\n")) return png_header(bytes);
  if (starts_with(bytes, "\xFF\xD8\xFF")) return jpeg_header(bytes);
  if (starts_with(bytes, "BM") && bytes.size() >= 18) return bmp_header(bytes);
  if (bytes.size() >= 3 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6' &&
      std::isspace(bytes[2]))
    return pnm_header(bytes);
  if (starts_with(bytes, std::string_view("II*\0", 4)) ||
      starts_with(bytes, std::string_view("MM\0*", 4)))
    return tiff_header(bytes);
  if (starts_with(bytes, "RIFF") && bytes.size() >= 12 &&
      std::memcmp(bytes.data() + 8, "WEBP", 4) == 0)
    return webp_header(bytes);
  not_an_image("no PNG, JPEG, BMP, PNM, TIFF or WebP signature");
}

cv::Mat decode_image(std::span<const unsigned char> bytes, std::int64_t max_pixels) {
  // IMREAD_COLOR lets the codec reduce 16-bit, grey and BGRA data to 8-bit BGR.
  return decode_checked(bytes, max_pixels, cv::IMREAD_COLOR);
}

cv::Mat load_image(const std::filesystem::path& path, std::int64_t max_pixels) {
  return load_checked(path, max_pixels, cv::IMREAD_COLOR);
}

cv::Mat load_mask(const std::filesystem::path& path, std::int64_t max_pixels) {
  cv::Mat grey = load_checked(path, max_pixels, cv::IMREAD_GRAYSCALE);
  // Masks saved as JPEG carry ringing around the edge: keep only clearly white pixels.
  cv::Mat mask;
  cv::threshold(grey, mask, 127, 255, cv::THRESH_BINARY);
  return mask;
}

}  // namespace shadescan
