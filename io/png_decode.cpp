#include "io/png_decode.hpp"

#include <png.h>

#include <csetjmp>
#include <cstring>
#include <string>
#include <vector>

#include "base/error.hpp"

namespace shadescan {
namespace {

// libpng reports errors by longjmp. Everything libpng touches lives in this plain struct, and the
// functions that call setjmp hold no object with a destructor, so a longjmp skips nothing.
struct PngRead {
  png_structp png = nullptr;
  png_infop info = nullptr;
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t at = 0;
  char error[200] = {};
  bool ran_out = false;      // the file ended before libpng was done: truncated
  bool bad_warning = false;  // a warning about the image data, not an ancillary chunk
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  png_bytep* rows = nullptr;
};

void remember(PngRead& r, const char* message) {
  if (r.error[0] == '\0') std::strncpy(r.error, message, sizeof r.error - 1);
}

void on_error(png_structp png, png_const_charp message) {
  remember(*static_cast<PngRead*>(png_get_error_ptr(png)), message);
  png_longjmp(png, 1);
}

// Warnings about ancillary chunks ("iCCP: known incorrect sRGB profile", "tEXt: ...") are about
// metadata the pipeline never uses, and common in real files. Any other warning is about the
// image data ("Too much image data", "Ignoring bad adaptive filter type") and fails the decode.
void on_warning(png_structp png, png_const_charp message) {
  auto& r = *static_cast<PngRead*>(png_get_error_ptr(png));
  const bool ancillary =
      std::strlen(message) >= 5 && message[0] >= 'a' && message[0] <= 'z' && message[4] == ':';
  if (ancillary) return;
  r.bad_warning = true;
  remember(r, message);
}

void on_read(png_structp png, png_bytep out, png_size_t n) {
  auto& r = *static_cast<PngRead*>(png_get_io_ptr(png));
  if (r.size - r.at < n) {
    r.ran_out = true;
    png_error(png, "the file ends early");
  }
  std::memcpy(out, r.data + r.at, n);
  r.at += n;
}

bool start(PngRead& r) {
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, on_error, on_warning);
  if (!r.png) return false;
  r.info = png_create_info_struct(r.png);
  if (!r.info) return false;
  png_set_read_fn(r.png, &r, on_read);
  // Bounds on metadata a hostile file may inflate (zTXt/iCCP bombs): the pipeline reads none.
  png_set_chunk_malloc_max(r.png, 8u << 20);
  png_set_chunk_cache_max(r.png, 128);
  png_set_user_limits(r.png, 0x7fffffff, 0x7fffffff);
  return true;
}

bool read_header(PngRead& r) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_read_info(r.png, r.info);
  r.width = png_get_image_width(r.png, r.info);
  r.height = png_get_image_height(r.png, r.info);
  return true;
}

// After read_header: sets up the conversion to 8-bit BGR and reads every row, then to IEND.
bool read_pixels(PngRead& r) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_set_expand(r.png);  // palette -> RGB, grey below 8 bits -> 8, tRNS -> alpha
  png_set_strip_16(r.png);
  png_set_strip_alpha(r.png);
  png_set_gray_to_rgb(r.png);
  png_set_bgr(r.png);
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  if (png_get_rowbytes(r.png, r.info) != std::size_t{r.width} * 3)
    png_error(r.png, "unexpected row size after conversion");
  png_read_image(r.png, r.rows);
  png_read_end(r.png, nullptr);
  return true;
}

class Reader {
 public:
  explicit Reader(std::span<const unsigned char> bytes) {
    r_.data = bytes.data();
    r_.size = bytes.size();
    if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0)
      throw Error(ErrorKind::bad_input, "not an image: no PNG signature");
    if (!start(r_)) throw Error(ErrorKind::internal, "libpng: out of memory");
  }
  ~Reader() { png_destroy_read_struct(&r_.png, r_.info ? &r_.info : nullptr, nullptr); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // A file cut short or damaged after IHDR still tells its size (and a size over the limit is
  // the better message, found without reading on); its pixels are then refused.
  ImageHeader header() {
    if (!read_header(r_)) {
      if (png_get_image_width(r_.png, r_.info) == 0) fail("header");
      r_.width = png_get_image_width(r_.png, r_.info);
      r_.height = png_get_image_height(r_.png, r_.info);
      cut_short_ = true;
    }
    if (r_.width == 0 || r_.height == 0 || r_.width > 0x7fffffff || r_.height > 0x7fffffff)
      throw Error(ErrorKind::bad_input, "damaged png header: size " + std::to_string(r_.width) +
                                            "x" + std::to_string(r_.height));
    return {"png", static_cast<int>(r_.width), static_cast<int>(r_.height)};
  }

  cv::Mat pixels() {
    if (cut_short_) fail("data");
    cv::Mat bgr(static_cast<int>(r_.height), static_cast<int>(r_.width), CV_8UC3);
    std::vector<png_bytep> rows(r_.height);
    for (int y = 0; y < bgr.rows; ++y) rows[static_cast<std::size_t>(y)] = bgr.ptr(y);
    r_.rows = rows.data();
    const bool ok = read_pixels(r_);
    r_.rows = nullptr;
    if (!ok || r_.bad_warning) fail("data");
    return bgr;
  }

 private:
  [[noreturn]] void fail(const char* part) {
    if (r_.ran_out)
      throw Error(ErrorKind::bad_input,
                  std::string("truncated png file: ") + (std::strcmp(part, "header") == 0
                                                             ? "ends inside the header"
                                                             : "ends before its IEND chunk"));
    throw Error(ErrorKind::bad_input, std::string("damaged png ") + part + ": " + r_.error);
  }

  PngRead r_;
  bool cut_short_ = false;
};

}  // namespace

ImageHeader png_header(std::span<const unsigned char> bytes) { return Reader(bytes).header(); }

cv::Mat decode_png(std::span<const unsigned char> bytes, std::int64_t max_pixels) {
  Reader reader(bytes);
  const ImageHeader h = reader.header();
  check_image_size(h, max_pixels);
  return reader.pixels();
}

}  // namespace shadescan
