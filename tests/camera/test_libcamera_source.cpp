// libcamera with no camera (the build machines have none and 0.0.3 has no virtual camera): the
// source waits, says which camera it waits for, and stays responsive.
#include <gtest/gtest.h>

#include "capture/camera/camera_sources.hpp"

namespace shadescan {
namespace {

using namespace std::chrono_literals;

bool eventually_waiting(const Source& source) {
  for (int i = 0; i < 400; ++i) {
    if (source.status().state == SourceState::waiting) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

TEST(LibcameraSource, WithoutCameraWaitsForAny) {
  auto source = make_libcamera_source({});
  ASSERT_TRUE(eventually_waiting(*source)) << source->status().last_error;
  EXPECT_EQ(source->status().last_error, "waiting for camera any");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(source->next(100ms).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);  // hang guard
  EXPECT_EQ(source->status().reconnects, 0u);
}

TEST(LibcameraSource, NamesTheCameraItWaitsFor) {
  auto source =
      make_libcamera_source({.camera = "/base/usb@1/camera", .width = 640, .height = 480});
  ASSERT_TRUE(eventually_waiting(*source));
  EXPECT_EQ(source->status().last_error, "waiting for camera /base/usb@1/camera");
  const auto start = std::chrono::steady_clock::now();
  source.reset();  // stopping while waiting is prompt
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
}

TEST(LibcameraSource, ConsecutiveSourcesShareTheOneCameraManager) {
  // libcamera aborts on a second CameraManager; a reload makes a new source before the old dies.
  auto first = make_libcamera_source({});
  auto second = make_libcamera_source({});
  EXPECT_TRUE(eventually_waiting(*first));
  EXPECT_TRUE(eventually_waiting(*second));
}

}  // namespace
}  // namespace shadescan
