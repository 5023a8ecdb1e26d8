#pragma once
// libcamera allows one CameraManager per process (a second one is a fatal error), so the
// source, a reloaded source and `shadescan devices` share one, started on first use. A new one
// is made once the last holder has let go (the libcamera source does so to enumerate again).

#include <libcamera/camera_manager.h>

#include <memory>

namespace shadescan {

// Throws Error(device) when the manager cannot start. Lives while any holder keeps it.
std::shared_ptr<libcamera::CameraManager> shared_camera_manager();

}  // namespace shadescan
