#pragma once
// Pictures written so that a reader never sees half of one.

#include <filesystem>
#include <opencv2/core.hpp>

namespace shadescan::render {

// Encodes as PNG and writes through a temporary file beside `path`, renamed into place. Throws
// Error(usage) when the path does not end in .png, Error(io) when it cannot be written (and then
// leaves nothing behind).
void write_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace shadescan::render
