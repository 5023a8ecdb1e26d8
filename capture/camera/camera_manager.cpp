#include "capture/camera/camera_manager.hpp"

#include <cstdlib>
#include <cstring>
#include <mutex>

#include "base/error.hpp"

namespace shadescan {

std::shared_ptr<libcamera::CameraManager> shared_camera_manager() {
  static std::mutex mutex;
  static std::weak_ptr<libcamera::CameraManager> current;
  std::lock_guard lock(mutex);
  if (auto manager = current.lock()) return manager;
  // libcamera logs its probing on stderr (INFO, and a WARN for every missing IPA module on
  // Debian); keep errors only unless the user chose LIBCAMERA_LOG_LEVELS.
  setenv("LIBCAMERA_LOG_LEVELS", "*:ERROR", 0);
  auto manager = std::make_shared<libcamera::CameraManager>();
  if (const int rc = manager->start(); rc != 0) {
    throw Error(ErrorKind::device,
                std::string{"libcamera camera manager did not start: "} + std::strerror(-rc));
  }
  current = manager;
  return manager;
}

}  // namespace shadescan
