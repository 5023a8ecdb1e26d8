#include "capture/camera/camera_manager.hpp"

#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "base/error.hpp"

namespace shadescan {
namespace {

// Held while a manager is made and while one is destroyed. The weak pointer expires when the
// last holder lets go, before its deleter has run: a manager made in that gap would be a second
// one alive (fatal in libcamera), so the maker also waits until `alive` is back to 0. Recursive:
// a manager that fails to start is destroyed while making it.
struct Lifetime {
  std::recursive_mutex mutex;
  std::condition_variable_any ended;
  int alive = 0;
};

Lifetime& lifetime() {
  static Lifetime l;
  return l;
}

}  // namespace

std::shared_ptr<libcamera::CameraManager> shared_camera_manager() {
  static std::weak_ptr<libcamera::CameraManager> current;
  Lifetime& l = lifetime();
  std::unique_lock lock(l.mutex);
  if (auto manager = current.lock()) return manager;
  l.ended.wait(lock, [&] { return l.alive == 0; });
  // libcamera logs its probing on stderr (INFO, and a WARN for every missing IPA module on
  // Debian); keep errors only unless the user chose LIBCAMERA_LOG_LEVELS.
  setenv("LIBCAMERA_LOG_LEVELS", "*:ERROR", 0);
  ++l.alive;
  std::shared_ptr<libcamera::CameraManager> manager(new libcamera::CameraManager,
                                                    [](libcamera::CameraManager* ending) {
                                                      Lifetime& lt = lifetime();
                                                      const std::lock_guard ending_lock(lt.mutex);
                                                      delete ending;
                                                      --lt.alive;
                                                      lt.ended.notify_all();
                                                    });
  if (const int rc = manager->start(); rc != 0) {
    throw Error(ErrorKind::device,
                std::string{"libcamera camera manager did not start: "} + std::strerror(-rc));
  }
  current = manager;
  return manager;
}

}  // namespace shadescan
