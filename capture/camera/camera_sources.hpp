#pragma once
// Live camera sources. Both keep trying to (re)open their camera with back-off and report it in
// their status, so a kiosk that boots before its camera is plugged in still comes up.

#include <memory>
#include <string>

#include "capture/camera_options.hpp"
#include "capture/source.hpp"

namespace shadescan {

// Never throws for a missing device: the source starts in state waiting/disconnected.
// Throws Error(config) for options that can never work (unknown format, zero buffers).
std::unique_ptr<Source> make_v4l2_source(const V4l2Options& options);
std::unique_ptr<Source> make_libcamera_source(const LibcameraOptions& options);

}  // namespace shadescan
