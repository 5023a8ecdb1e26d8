#pragma once
// The file-backed fake camera: frames from a directory of images (name order) or from a video
// file OpenCV can open, paced at `fps` and stamped with their capture time as a camera would.

#include <cstdint>
#include <filesystem>
#include <memory>

#include "capture/source.hpp"

namespace shadescan {

struct ReplayOptions {
  std::filesystem::path path;  // a directory of images or a video file
  double fps = 30;             // 0 = as fast as the pipeline takes them (live: 500 fps)
  int loop = 1;                // passes over the input; 0 = forever
  bool live = false;           // true: lose frames like a camera when the pipeline falls behind
  std::int64_t max_pixels = 50'000'000;
};

// File extensions a replay directory is read for; other files (a README, ...) are not frames.
bool is_replay_image(const std::filesystem::path& path);

// Throws Error(config) naming source.path when the path is missing, an empty directory, or a file
// OpenCV cannot open as a video.
std::unique_ptr<Source> make_replay_source(const ReplayOptions& options);

}  // namespace shadescan
