#pragma once
// Test helpers for driving the real V4L2 code against libfakev4l2.so, which is preloaded into
// these test processes (see CMakeLists.txt). Each test uses its own device path, so the fake's
// per-path unplug state never leaks from one test into another.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support/temp_dir.hpp"

namespace shadescan::test {

inline const char* kFakeVariables[] = {
    "FAKEV4L2_DEVICE",       "FAKEV4L2_FRAMES",          "FAKEV4L2_FORMATS",
    "FAKEV4L2_UNPLUG_AFTER", "FAKEV4L2_REPLUG_AFTER_MS", "FAKEV4L2_STALL_AFTER",
    "FAKEV4L2_SHORT_FRAMES", "FAKEV4L2_CORRUPT_MJPEG",   "FAKEV4L2_MJPEG_KEEP_DHT",
    "FAKEV4L2_FAIL_ONCE",    "FAKEV4L2_ERROR_AFTER"};

// Sets the fake's script for one test; clears every FAKEV4L2_ variable before and after.
class FakeScript {
 public:
  explicit FakeScript(std::vector<std::pair<std::string, std::string>> variables) {
    clear();
    for (const auto& [name, value] : variables) setenv(name.c_str(), value.c_str(), 1);
  }
  ~FakeScript() { clear(); }
  FakeScript(const FakeScript&) = delete;
  FakeScript& operator=(const FakeScript&) = delete;

 private:
  static void clear() {
    for (const char* name : kFakeVariables) unsetenv(name);
  }
};

// True when libfakev4l2.so is really mapped into this process (not merely named in LD_PRELOAD).
inline bool fake_preloaded() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find("libfakev4l2.so") != std::string::npos) return true;
  }
  return false;
}

inline std::string device_for_test() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string{"/dev/video-fake-"} + info->test_suite_name() + "-" + info->name();
}

// Uniformly coloured PNGs in dir (a TempDir's, removed with the test): the colour survives
// YUYV/MJPEG round trips measurably.
inline void make_frames(const std::filesystem::path& dir, const cv::Scalar& bgr, int count = 3) {
  for (int i = 0; i < count; ++i) {
    cv::Mat image(480, 640, CV_8UC3, bgr);
    cv::imwrite((dir / ("frame" + std::to_string(i) + ".png")).string(), image);
  }
}

// Polls pred every 5 ms until it holds or the limit passes (a hang guard, not a timing check).
inline bool eventually(const std::function<bool()>& pred,
                       std::chrono::milliseconds limit = std::chrono::seconds(5)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

// True when the machine has no /dev/video* node (the build machines have none).
inline bool v4l2_nodes_absent() {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
    if (entry.path().filename().string().rfind("video", 0) == 0) return false;
  }
  return true;
}

inline int open_fd_count() {
  int count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    ++count;
  }
  return count;
}

inline long rss_kib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

}  // namespace shadescan::test
