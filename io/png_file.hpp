#pragma once
// PNG pictures: encoded once here for every writer (renders, previews, OBJ textures), and
// written so that a reader never sees half of one.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace shadescan {

// How hard the encoder works. `small`: zlib level 3 with libpng's adaptive filters, for files
// that are kept (renders, textures). `fast`: level 1 with the Up filter, for a picture made for
// every frame (the daemon's preview): on rendered 480x360 pictures two to two and a half times
// as fast, for up to 6 % more bytes.
enum class PngEffort { small, fast };

// The PNG bytes of an 8-bit BGR, BGRA or grey image. Throws Error(io) when it does not encode.
std::string encode_png(const cv::Mat& image, PngEffort effort = PngEffort::small);

// Encodes as PNG and writes it with the one atomic write (base/files.hpp). Throws Error(usage)
// when the path does not end in .png, Error(io) when it cannot be written (and then leaves
// nothing behind).
void write_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace shadescan
