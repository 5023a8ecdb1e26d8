#include "capture/camera/camera_manager.hpp"

#include <cstdlib>
#include <cstring>
#include <mutex>

#include "base/error.hpp"

namespace shadescan {
namespace {

// Held while a manager is made and while one is destroyed: the weak pointer expires when the
// last holder lets go, before the destructor has run, and a manager made in that gap would be
// a second one (fatal). Recursive: a manager that fails to start is destroyed while making it.
std::recursive_mutex& lifetime_mutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

}  // namespace

std::shared_ptr<libcamera::CameraManager> shared_camera_manager() {
  static std::weak_ptr<libcamera::CameraManager> current;
  std::lock_guard lock(lifetime_mutex());
  if (auto manager = current.lock()) return manager;
  // libcamera logs its probing on stderr (INFO, and a WARN for every missing IPA module on
  // Debian); keep errors only unless the user chose LIBCAMERA_LOG_LEVELS.
  setenv("LIBCAMERA_LOG_LEVELS", "*:ERROR", 0);
  std::shared_ptr<libcamera::CameraManager> manager(new libcamera::CameraManager,
                                                    [](libcamera::CameraManager* ending) {
                                                      std::lock_guard ending_lock(lifetime_mutex());
                                                      delete ending;
                                                    });
  if (const int rc = manager->start(); rc != 0) {
    throw Error(ErrorKind::device,
                std::string{"libcamera camera manager did not start: "} + std::strerror(-rc));
  }
  current = manager;
  return manager;
}

}  // namespace shadescan
