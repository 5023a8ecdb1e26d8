#include "fake_config.hpp"

#include <linux/videodev2.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace shadescan::fakev4l2 {
namespace {

std::string env(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string{} : std::string{value};
}

template <typename T>
std::optional<T> env_number(const char* name) {
  const std::string text = env(name);
  if (text.empty()) return std::nullopt;
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) {
    std::fprintf(stderr, "fakev4l2: ignoring %s=%s (not a number)\n", name, text.c_str());
    return std::nullopt;
  }
  return value;
}

bool env_flag(const char* name) {
  const std::string text = env(name);
  return !text.empty() && text != "0";
}

std::vector<std::uint32_t> parse_formats(const std::string& text) {
  std::vector<std::uint32_t> formats;
  std::stringstream list(text.empty() ? std::string{"yuyv,mjpeg"} : text);
  std::string name;
  while (std::getline(list, name, ',')) {
    if (name == "yuyv")
      formats.push_back(V4L2_PIX_FMT_YUYV);
    else if (name == "mjpeg")
      formats.push_back(V4L2_PIX_FMT_MJPEG);
    else if (name == "grey")
      formats.push_back(V4L2_PIX_FMT_GREY);
    else
      std::fprintf(stderr, "fakev4l2: ignoring unknown format '%s'\n", name.c_str());
  }
  if (formats.empty()) formats = {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG};
  return formats;
}

// The ioctls a test may make fail once, by the names the header comment gives them.
std::vector<unsigned long> parse_fail_once(const std::string& text) {
  static const std::pair<const char*, unsigned long> kNames[] = {
      {"s_fmt", VIDIOC_S_FMT},
      {"try_fmt", VIDIOC_TRY_FMT},
      {"reqbufs", VIDIOC_REQBUFS},
      {"streamon", VIDIOC_STREAMON},
  };
  std::vector<unsigned long> requests;
  std::stringstream list(text);
  std::string name;
  while (std::getline(list, name, ',')) {
    bool known = false;
    for (const auto& [known_name, request] : kNames) {
      if (name == known_name) {
        requests.push_back(request);
        known = true;
      }
    }
    if (!known)
      std::fprintf(stderr, "fakev4l2: ignoring unknown FAKEV4L2_FAIL_ONCE '%s'\n", name.c_str());
  }
  return requests;
}

}  // namespace

FakeConfig read_fake_config() {
  FakeConfig config;
  config.device = env("FAKEV4L2_DEVICE");
  config.frames_dir = env("FAKEV4L2_FRAMES");
  config.formats = parse_formats(env("FAKEV4L2_FORMATS"));
  config.unplug_after = env_number<std::uint64_t>("FAKEV4L2_UNPLUG_AFTER");
  config.replug_after_ms = env_number<std::int64_t>("FAKEV4L2_REPLUG_AFTER_MS");
  config.stall_after = env_number<std::uint64_t>("FAKEV4L2_STALL_AFTER");
  config.error_after = env_number<std::uint64_t>("FAKEV4L2_ERROR_AFTER");
  config.first_frame_ms = env_number<std::uint64_t>("FAKEV4L2_FIRST_FRAME_MS");
  config.short_frames = env_flag("FAKEV4L2_SHORT_FRAMES");
  config.corrupt_mjpeg = env_flag("FAKEV4L2_CORRUPT_MJPEG");
  config.keep_dht = env_flag("FAKEV4L2_MJPEG_KEEP_DHT");
  config.fail_once = parse_fail_once(env("FAKEV4L2_FAIL_ONCE"));
  return config;
}

}  // namespace shadescan::fakev4l2
