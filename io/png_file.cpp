#include "io/png_file.hpp"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "base/error.hpp"
#include "base/files.hpp"
#include "base/text.hpp"

namespace shadescan {

std::string encode_png(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  try {
    if (image.empty() || !cv::imencode(".png", image, bytes))
      throw Error(ErrorKind::io, "cannot encode the picture as PNG");
  } catch (const cv::Exception& e) {
    throw Error(ErrorKind::io, std::string("cannot encode the picture as PNG: ") + e.what());
  }
  return {bytes.begin(), bytes.end()};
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
