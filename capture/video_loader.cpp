#include <mutex>
#include <string>
#include <system_error>

#include "base/error.hpp"
#include "base/module.hpp"
#include "capture/video_reader.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;

using OpenFunction = VideoReader* (*)(const char*, char*, std::size_t);

OpenFunction load() {
  static std::mutex mutex;
  static OpenFunction open = nullptr;
  static std::string failure;  // tried once: a missing module stays missing
  const std::lock_guard lock(mutex);
  if (open) return open;
  if (failure.empty()) {
    try {
      // Never unloaded: GStreamer and ffmpeg keep threads and atexit handlers of their own.
      open = reinterpret_cast<OpenFunction>(module_symbol(
          module_path("shadescan_video.so", SHADESCAN_BUILD_DIR, SHADESCAN_MODULE_BUILD_DIR),
          "shadescan_video_open"));
    } catch (const Error& e) {
      failure = std::string("video replay: ") + e.what();
    }
  }
  if (!open) throw Error(ErrorKind::io, failure);
  return open;
}

}  // namespace

std::unique_ptr<VideoReader> open_video(const fs::path& path) {
  const OpenFunction open = load();
  char error[256] = {};
  std::unique_ptr<VideoReader> video(open(path.c_str(), error, sizeof error));
  if (!video) throw Error(ErrorKind::bad_input, "cannot replay " + path.string() + ": " + error);
  return video;
}

}  // namespace shadescan
