#pragma once
// Live camera sources. Both keep trying to (re)open their camera with back-off and report it in
// their status, so a kiosk that boots before its camera is plugged in still comes up.

#include <memory>
#include <string>

#include "capture/source.hpp"

namespace shadescan {

struct V4l2Options {
  std::string device = "/dev/video0";
  std::string format = "auto";  // "auto" | "yuyv" | "mjpeg" | "grey"
  int width = 640;
  int height = 480;
  int fps = 30;
  int buffers = 4;
  int timeout_ms = 1000;
  // Reopen back-off after a loss: doubles from min to max, reset by the first good frame.
  int reconnect_min_ms = 100;
  int reconnect_max_ms = 2000;
};

struct LibcameraOptions {
  std::string camera;  // libcamera id; empty = the first camera
  int width = 640;
  int height = 480;
};

// Never throws for a missing device: the source starts in state waiting/disconnected.
// Throws Error(config) for options that can never work (unknown format, zero buffers).
std::unique_ptr<Source> make_v4l2_source(const V4l2Options& options);
std::unique_ptr<Source> make_libcamera_source(const LibcameraOptions& options);

}  // namespace shadescan
