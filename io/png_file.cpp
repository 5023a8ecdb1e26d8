#include "io/png_file.hpp"

#include <png.h>

#include <csetjmp>
#include <new>
#include <vector>

#include "base/error.hpp"
#include "base/files.hpp"
#include "base/text.hpp"

namespace shadescan {
namespace {

// As in png_decode.cpp: libpng longjmps on error, so what it touches is plain data and the
// function with setjmp holds nothing with a destructor.
struct PngWrite {
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::string* out = nullptr;
  png_bytep* rows = nullptr;
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int color_type = 0;
  PngEffort effort = PngEffort::small;
};

void on_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void on_warning(png_structp, png_const_charp) {}

void on_write(png_structp png, png_bytep data, png_size_t n) {
  auto& w = *static_cast<PngWrite*>(png_get_io_ptr(png));
  try {
    w.out->append(reinterpret_cast<const char*>(data), n);
  } catch (const std::bad_alloc&) {
    png_error(png, "out of memory");
  }
}

void on_flush(png_structp) {}

bool write_png_rows(PngWrite& w) {
  if (setjmp(png_jmpbuf(w.png))) return false;
  png_set_write_fn(w.png, &w, on_write, on_flush);
  png_set_IHDR(w.png, w.info, w.width, w.height, 8, w.color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Renders are written per frame: zlib level 3 is a third of the time of 6 for a few percent
  // more bytes. A preview goes faster still: one filter instead of trying all five on every row.
  if (w.effort == PngEffort::fast) {
    png_set_compression_level(w.png, 1);
    png_set_filter(w.png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  } else {
    png_set_compression_level(w.png, 3);
  }
  png_write_info(w.png, w.info);
  if (w.color_type != PNG_COLOR_TYPE_GRAY) png_set_bgr(w.png);
  png_write_image(w.png, w.rows);
  png_write_end(w.png, nullptr);
  return true;
}

}  // namespace

std::string encode_png(const cv::Mat& image, PngEffort effort) {
  int color_type = 0;
  if (image.type() == CV_8UC3) {
    color_type = PNG_COLOR_TYPE_RGB;
  } else if (image.type() == CV_8UC4) {
    color_type = PNG_COLOR_TYPE_RGB_ALPHA;
  } else if (image.type() == CV_8UC1) {
    color_type = PNG_COLOR_TYPE_GRAY;
  } else {
    throw Error(ErrorKind::io, "cannot encode the picture as PNG: not 8-bit grey, BGR or BGRA");
  }
  if (image.empty()) throw Error(ErrorKind::io, "cannot encode an empty picture as PNG");
  std::string out;
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y)
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.ptr(y));  // only read
  PngWrite w;
  w.out = &out;
  w.rows = rows.data();
  w.width = static_cast<png_uint_32>(image.cols);
  w.height = static_cast<png_uint_32>(image.rows);
  w.color_type = color_type;
  w.effort = effort;
  w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, on_error, on_warning);
  if (w.png) w.info = png_create_info_struct(w.png);
  const bool ok = w.info && write_png_rows(w);
  png_destroy_write_struct(&w.png, &w.info);
  if (!ok) throw Error(ErrorKind::io, "cannot encode the picture as PNG");
  return out;
}

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  if (lowercase_extension(path) != "png") {
    throw Error(ErrorKind::usage, "'" + path.string() + "': pictures are written as .png");
  }
  std::string bytes;
  try {
    bytes = encode_png(image);
  } catch (const Error&) {
    throw Error(ErrorKind::io, "cannot encode '" + path.string() + "' as PNG");
  }
  write_file_atomic(path, bytes);
}

}  // namespace shadescan
