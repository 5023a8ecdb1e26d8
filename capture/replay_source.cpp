#include "capture/replay_source.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "base/files.hpp"
#include "base/text.hpp"
#include "capture/latest_slot.hpp"
#include "capture/video_reader.hpp"
#include "io/image_decode.hpp"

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
  if (files.empty())
    bad_path(dir, "no image files (.png, .jpg, .jpeg, .webp; .bmp, .pnm, .tif are refused) in it");
  return files;
}

// One frame as the replay's "sensor" delivers it: the file's bytes, undecoded, so that a frame
// superseded in the slot costs no decoding; a video frame comes decoded (a video decoder must
// decode every frame anyway: later frames are predicted from earlier ones).
struct RecordedFrame {
  std::string origin;
  std::vector<unsigned char> bytes;
  cv::Mat decoded;
  std::optional<Error> failure;
};

// The input, frame after frame and pass after pass, on whichever thread plays it.
class Recording {
 public:
  explicit Recording(const ReplayOptions& options) : options_(options) {
    std::error_code ec;
    const fs::file_status st = fs::status(options_.path, ec);
    if (ec) bad_path(options_.path, ec.message());
    if (fs::is_directory(st)) {
      files_ = replay_images(options_.path);
    } else {
      video_ = open_video_or_refuse();
    }
  }

  // The next frame, or nothing when the last pass is over (`error` then says why, if it ended
  // early).
  std::optional<RecordedFrame> next(std::string& error) {
    return files_.empty() ? next_video_frame(error) : next_file();
  }

 private:
  // Starts the next pass over the input, or ends the replay after the last.
  bool next_pass() {
    ++pass_;
    return options_.loop == 0 || pass_ < options_.loop;
  }

  std::optional<RecordedFrame> next_file() {
    if (index_ == files_.size()) {
      if (!next_pass()) return std::nullopt;
      index_ = 0;
    }
    const fs::path& path = files_[index_++];
    RecordedFrame frame;
    frame.origin = path.filename().string();
    try {
      frame.bytes = read_regular_file(path);
    } catch (const Error& e) {
      frame.failure = e;
    }
    return frame;
  }

  std::optional<RecordedFrame> next_video_frame(std::string& error) {
    RecordedFrame frame;
    frame.origin = options_.path.filename().string();
    cv::Mat picture;
    if (!video_->read(picture)) {
      if (pass_frames_ == 0) {  // a pass that yields nothing would loop forever
        error = "the video has no frames";
        return std::nullopt;
      }
      if (!next_pass()) return std::nullopt;
      pass_frames_ = 0;
      video_.reset();
      video_ = open_video(options_.path);  // seeking to frame 0 is unreliable across containers
      if (!video_->read(picture)) {
        error = "cannot reopen the video";
        return std::nullopt;
      }
    }
    ++pass_frames_;
    if (static_cast<std::int64_t>(picture.total()) > options_.max_pixels) {
      frame.failure = Error(ErrorKind::bad_input, "video frame exceeds max_pixels");
    } else if (picture.type() != CV_8UC3) {
      frame.failure = Error(ErrorKind::bad_input, "video frame is not 8-bit BGR");
    } else {
      frame.decoded = picture;
    }
    return frame;
  }

  std::unique_ptr<VideoReader> open_video_or_refuse() const {
    try {
      return open_video(options_.path);
    } catch (const Error& e) {
      bad_path(options_.path, e.what());
    }
  }

  ReplayOptions options_;
  std::vector<fs::path> files_;  // empty for a video
  std::unique_ptr<VideoReader> video_;
  std::size_t index_ = 0;
  int pass_ = 0;
  std::uint64_t pass_frames_ = 0;
};

Clock::duration period_of(double fps) {
  if (fps <= 0) return Clock::duration::zero();
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
}

// A recorded frame as the daemon takes it: decoded on the thread that takes it, or left encoded
// for decode_frame when the source hands out encoded frames.
Frame decoded(RecordedFrame recorded, std::int64_t max_pixels, bool encoded) {
  Frame frame;
  frame.origin = std::move(recorded.origin);
  frame.failure = std::move(recorded.failure);
  frame.bgr = recorded.decoded;
  frame.encoded = std::move(recorded.bytes);
  frame.max_pixels = max_pixels;
  if (!encoded) decode_frame(frame);
  return frame;
}

// Played at the pace the daemon asks: every frame is delivered, none is lost.
class PacedReplay final : public Source {
 public:
  explicit PacedReplay(const ReplayOptions& options)
      : recording_(options), max_pixels_(options.max_pixels), period_(period_of(options.fps)) {}

  std::optional<Frame> next(std::chrono::milliseconds timeout) override {
    if (status_.state == SourceState::finished) return std::nullopt;
    // A camera delivers on its own clock: the next frame is due one period after the last.
    const Clock::time_point due = last_ + period_;
    const Clock::time_point now = Clock::now();
    if (started_ && due > now) {
      std::this_thread::sleep_for(std::min<Clock::duration>(due - now, timeout));
      if (Clock::now() < due) return std::nullopt;
    }
    std::optional<RecordedFrame> recorded = recording_.next(status_.last_error);
    if (!recorded) {
      status_.state = SourceState::finished;
      return std::nullopt;
    }
    Frame frame = decoded(std::move(*recorded), max_pixels_, encoded_);
    if (frame.failure) status_.last_error = frame.failure->what();
    started_ = true;
    last_ = Clock::now();
    frame.captured_at = std::chrono::system_clock::now();
    frame.sequence = status_.captured++;
    status_.state = SourceState::streaming;
    return frame;
  }

  SourceStatus status() const override { return status_; }
  bool live() const override { return false; }
  void hand_out_encoded() override { encoded_ = true; }

 private:
  Recording recording_;
  bool encoded_ = false;
  std::int64_t max_pixels_;
  Clock::duration period_;
  Clock::time_point last_{};
  bool started_ = false;
  SourceStatus status_;
};

// Played like a camera: a thread of its own delivers frames on the replay's clock into a
// one-frame slot, whether or not the daemon keeps up; the daemon gets the newest, and frames it
// never took are counted as superseded without having been decoded.
class LiveReplay final : public Source {
 public:
  // fps = 0 plays like a 500 fps camera: far faster than any pipeline, yet a consumer that keeps
  // up (a test reading every frame) is not outrun by a player that never pauses.
  explicit LiveReplay(const ReplayOptions& options)
      : recording_(options),
        max_pixels_(options.max_pixels),
        period_(options.fps > 0 ? period_of(options.fps) : std::chrono::milliseconds(2)) {
    player_ = std::thread([this] { play(); });
  }

  ~LiveReplay() override {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    stopped_.notify_all();
    slot_.close();
    player_.join();
  }

  std::optional<Frame> next(std::chrono::milliseconds timeout) override {
    std::optional<RecordedFrame> recorded = slot_.take_until(Clock::now() + timeout);
    if (!recorded) {
      // Every put happened before played_out_ was set: once it is, one more look at the slot
      // finds the last frame if it came meanwhile, and otherwise the replay is over.
      if (!played_out_) return std::nullopt;
      recorded = slot_.take_until(Clock::now());
      if (!recorded) {
        set_state(SourceState::finished);
        return std::nullopt;
      }
    }
    Frame frame = decoded(std::move(*recorded), max_pixels_, encoded_);
    std::lock_guard lock(mutex_);
    if (frame.failure) status_.last_error = frame.failure->what();
    frame.captured_at = std::chrono::system_clock::now();
    frame.sequence = delivered_++;
    return frame;
  }

  SourceStatus status() const override {
    std::lock_guard lock(mutex_);
    return status_;
  }
  void hand_out_encoded() override { encoded_ = true; }

 private:
  void set_state(SourceState state) {
    std::lock_guard lock(mutex_);
    status_.state = state;
  }

  void play() {
    std::string error;
    for (Clock::time_point due = Clock::now();; due += period_) {
      {
        std::unique_lock lock(mutex_);
        if (stopped_.wait_until(lock, due, [&] { return stop_; })) return;
      }
      std::optional<RecordedFrame> frame = recording_.next(error);
      if (!frame) break;
      const bool replaced = slot_.put(std::move(*frame));
      std::lock_guard lock(mutex_);
      ++status_.captured;
      if (replaced) ++status_.dropped.superseded;
      status_.state = SourceState::streaming;
    }
    {
      std::lock_guard lock(mutex_);
      if (!error.empty()) status_.last_error = error;
    }
    played_out_ = true;
    slot_.close();  // a waiting next() returns now; what is still in the slot is still taken
  }

  Recording recording_;   // only the player thread touches it
  bool encoded_ = false;  // read and written by the taking thread only
  std::int64_t max_pixels_;
  Clock::duration period_;
  LatestSlot<RecordedFrame> slot_;
  mutable std::mutex mutex_;
  std::condition_variable stopped_;
  bool stop_ = false;
  std::atomic<bool> played_out_{false};
  std::uint64_t delivered_ = 0;
  SourceStatus status_;
  std::thread player_;  // last: starts after everything it uses exists
};

}  // namespace

bool is_replay_image(const std::filesystem::path& path) {
  static constexpr std::array<const char*, 11> extensions = {
      "png", "jpg", "jpeg", "bmp", "pnm", "ppm", "pgm", "pbm", "tif", "tiff", "webp"};
  const std::string ext = lowercase_extension(path);
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

std::unique_ptr<Source> make_replay_source(const ReplayOptions& options) {
  if (options.live) return std::make_unique<LiveReplay>(options);
  return std::make_unique<PacedReplay>(options);
}

}  // namespace shadescan
