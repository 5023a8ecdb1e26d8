// shadescan_video.so: the one place OpenCV's videoio is linked (see video_reader.hpp).
#include <cstdio>
#include <opencv2/videoio.hpp>

#include "capture/video_reader.hpp"

namespace {

class OpenCvVideo final : public shadescan::VideoReader {
 public:
  explicit OpenCvVideo(const std::string& path) : capture_(path) {}
  bool opened() const { return capture_.isOpened(); }
  bool read(cv::Mat& bgr) override {
    try {
      return capture_.read(bgr) && !bgr.empty();
    } catch (const cv::Exception&) {
      return false;  // a damaged container ends the pass like its end would
    }
  }

 private:
  cv::VideoCapture capture_;
};

}  // namespace

// The module's one entry point, looked up by name: a plain C symbol. Returns nullptr when the
// file does not open as a video, with the reason in `error`.
extern "C" [[gnu::visibility("default")]] shadescan::VideoReader* shadescan_video_open(
    const char* path, char* error, std::size_t error_size) {
  try {
    auto video = std::make_unique<OpenCvVideo>(path);
    if (!video->opened()) {
      std::snprintf(error, error_size, "OpenCV cannot open it as a video");
      return nullptr;
    }
    return video.release();
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return nullptr;
  }
}
