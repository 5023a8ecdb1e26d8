#include "replay_source.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <opencv2/videoio.hpp>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "pipeline/image_io.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

[[noreturn]] void bad_path(const fs::path& path, const std::string& why) {
  throw Error(ErrorKind::config, "source.path: " + path.string() + ": " + why);
}

std::vector<fs::path> replay_images(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.starts_with(".") || !is_replay_image(it->path())) continue;
    if (it->is_regular_file(ec)) files.push_back(it->path());
  }
  if (ec) bad_path(dir, ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) bad_path(dir, "no image files (.png, .jpg, .bmp, .pnm, .tif, .webp) in it");
  return files;
}

class ReplaySource final : public Source {
 public:
  explicit ReplaySource(const ReplayOptions& options) : options_(options) {
    std::error_code ec;
    const fs::file_status st = fs::status(options_.path, ec);
    if (ec) bad_path(options_.path, ec.message());
    if (fs::is_directory(st)) {
      files_ = replay_images(options_.path);
    } else {
      open_video();
      if (!video_.isOpened()) bad_path(options_.path, "OpenCV cannot open it as a video");
    }
    if (options_.fps > 0)
      period_ = std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(1.0 / options_.fps));
  }

  std::optional<Frame> next(std::chrono::milliseconds timeout) override {
    if (status_.state == SourceState::finished) return std::nullopt;
    // A camera delivers on its own clock: the next frame is due one period after the last.
    const Clock::time_point due = last_ + period_;
    const Clock::time_point now = Clock::now();
    if (started_ && due > now) {
      const auto wait = std::min<Clock::duration>(due - now, timeout);
      std::this_thread::sleep_for(wait);
      if (Clock::now() < due) return std::nullopt;
    }
    std::optional<Frame> frame = files_.empty() ? next_video_frame() : next_image();
    if (!frame) return std::nullopt;
    started_ = true;
    last_ = Clock::now();
    frame->captured_at = std::chrono::system_clock::now();
    frame->sequence = sequence_++;
    status_.state = SourceState::streaming;
    return frame;
  }

  SourceStatus status() const override { return status_; }
  bool live() const override { return options_.live; }

 private:
  // Starts the next pass over the input, or finishes the replay after the last.
  bool next_pass() {
    ++pass_;
    if (options_.loop != 0 && pass_ >= options_.loop) {
      status_.state = SourceState::finished;
      return false;
    }
    return true;
  }

  std::optional<Frame> next_image() {
    if (index_ == files_.size()) {
      if (!next_pass()) return std::nullopt;
      index_ = 0;
    }
    const fs::path& path = files_[index_++];
    Frame frame;
    frame.origin = path.filename().string();
    try {
      frame.bgr = load_image(path, options_.max_pixels);
    } catch (const Error& e) {
      frame.failure = e;
      status_.last_error = e.what();
    }
    return frame;
  }

  void open_video() {
    video_.release();
    video_.open(options_.path.string());
  }

  std::optional<Frame> next_video_frame() {
    Frame frame;
    frame.origin = options_.path.filename().string();
    cv::Mat picture;
    if (!video_.read(picture) || picture.empty()) {
      if (pass_frames_ == 0) {  // a pass that yields nothing would loop forever
        status_.last_error = "the video has no frames";
        status_.state = SourceState::finished;
        return std::nullopt;
      }
      if (!next_pass()) return std::nullopt;
      pass_frames_ = 0;
      open_video();  // seeking to frame 0 is unreliable across container formats
      if (!video_.read(picture) || picture.empty()) {
        status_.last_error = "cannot reopen the video";
        status_.state = SourceState::finished;
        return std::nullopt;
      }
    }
    ++pass_frames_;
    if (static_cast<std::int64_t>(picture.total()) > options_.max_pixels) {
      frame.failure = Error(ErrorKind::bad_input, "video frame exceeds max_pixels");
    } else if (picture.type() != CV_8UC3) {
      frame.failure = Error(ErrorKind::bad_input, "video frame is not 8-bit BGR");
    } else {
      frame.bgr = picture;
    }
    return frame;
  }

  ReplayOptions options_;
  std::vector<fs::path> files_;  // empty for a video
  cv::VideoCapture video_;
  std::size_t index_ = 0;
  int pass_ = 0;
  std::uint64_t pass_frames_ = 0;
  std::uint64_t sequence_ = 0;
  Clock::duration period_{0};
  Clock::time_point last_{};
  bool started_ = false;
  SourceStatus status_;
};

}  // namespace

bool is_replay_image(const std::filesystem::path& path) {
  static constexpr std::array<const char*, 11> extensions = {
      ".png", ".jpg", ".jpeg", ".bmp", ".pnm", ".ppm", ".pgm", ".pbm", ".tif", ".tiff", ".webp"};
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

std::unique_ptr<Source> make_replay_source(const ReplayOptions& options) {
  return std::make_unique<ReplaySource>(options);
}

}  // namespace shadescan
