#pragma once
// Writing a scene's pictures to files, all or nothing: every file is encoded in memory, written
// to a temporary name beside its target and synced, and only then renamed into place, so a
// failure leaves nothing at any output path.

#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "synth/scene.hpp"

namespace shadescan::synth {

// Where to write each picture; an empty path means "not wanted".
struct SceneFiles {
  std::filesystem::path image;  // 8-bit BGR; format by extension (.png, .bmp, .ppm, .tiff, ...)
  std::filesystem::path depth;  // see encode_depth
  std::filesystem::path mask;   // 8-bit, 255 = object; format by extension, usually .png
};

// Depth in px, by extension: .tiff / .tif = 32-bit float TIFF (exact); .exr = 32-bit float
// OpenEXR (exact); .png or .png16 = 16-bit PNG holding round(depth * 100), i.e. centi-px, so at
// most 655.35 px. Throws Error(usage) for another extension or a depth beyond the PNG's range.
std::vector<unsigned char> encode_depth(const cv::Mat& depth, const std::filesystem::path& path);

// 8-bit picture by extension; throws Error(usage) when OpenCV cannot write that extension.
std::vector<unsigned char> encode_picture(const cv::Mat& picture,
                                          const std::filesystem::path& path);

// Writes the wanted files of `scene`. Throws Error(usage) for a bad extension or two outputs
// naming one file, Error(io) when a file cannot be written; either way no output path changes.
void write_scene_files(const Scene& scene, const SceneFiles& files);

// 1 / 100 px: the unit of depth in 16-bit PNG files.
inline constexpr double png_depth_per_px = 100.0;

}  // namespace shadescan::synth
