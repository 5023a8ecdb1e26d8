#pragma once
// Video files for replay, read through OpenCV's videoio. videoio links ffmpeg and GStreamer: 243
// shared libraries that cost every program linking them a third of a second before main (and a
// window in which a SIGTERM kills the daemon half started). So it lives in a module of its own,
// shadescan_video.so, loaded by open_video the first time a video is replayed; nothing else
// of the project links it.

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>

namespace shadescan {

class VideoReader {
 public:
  virtual ~VideoReader() = default;
  // The next frame, 8-bit BGR as the container's decoder gives it; false at the end.
  virtual bool read(cv::Mat& bgr) = 0;
};

// Throws Error(io) when the module cannot be loaded, Error(bad_input) when the file cannot be
// opened as a video. The module is found as base/module.hpp says.
std::unique_ptr<VideoReader> open_video(const std::filesystem::path& path);

}  // namespace shadescan
