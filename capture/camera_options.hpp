#pragma once
// What the [source] table says of a live camera: plain options, so that the configuration can
// hold them without linking the camera code (capture/camera/), which only the daemon and the
// CLI's `devices` need.

#include <string>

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

}  // namespace shadescan
