// LibcameraSession against the fake camera, found by libcamera's own enumeration (the fake's
// sysfs and media node; see tests/fakev4l2/fakev4l2.cpp): it streams the camera's frames, and
// an open that fails after acquire() leaves the camera released for the next attempt. The
// fake is preloaded into this process (tests/fakev4l2/preload_main.cpp).
#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "capture/camera/camera_manager.hpp"
#include "capture/camera/libcamera_session.hpp"
#include "fake_camera.hpp"

namespace shadescan {
namespace {

using namespace std::chrono_literals;

class LibcameraSessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::fake_preloaded()) GTEST_SKIP() << "libfakev4l2.so is not preloaded";
  }
  // libcamera enumerates when its manager starts: the script is set first, and each test's
  // manager ends with the test (the shared one lives while a holder keeps it).
  std::shared_ptr<libcamera::Camera> the_camera() {
    manager = shared_camera_manager();
    const auto cameras = manager->cameras();
    EXPECT_EQ(cameras.size(), 1u);
    return cameras.empty() ? nullptr : cameras.front();
  }
  void TearDown() override { manager.reset(); }

  std::shared_ptr<libcamera::CameraManager> manager;
};

TEST_F(LibcameraSessionTest, StreamsTheFakeCamerasFrames) {
  test::FakeScript script({{"FAKEV4L2_DEVICE", test::device_for_test()}});
  const auto camera = the_camera();
  ASSERT_NE(camera, nullptr);
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<RawFrame> frames;
  {
    LibcameraSession session(camera, LibcameraOptions{.camera = "", .width = 640, .height = 480},
                             [&](RawFrame frame) {
                               std::lock_guard lock(mutex);
                               frames.push_back(std::move(frame));
                               arrived.notify_all();
                             });
    std::unique_lock lock(mutex);
    // A hang guard, not a timing requirement: 3 frames take 0.1 s at the fake's 30 fps.
    ASSERT_TRUE(arrived.wait_for(lock, 10s, [&] { return frames.size() >= 3; }));
  }
  const RawFrame& frame = frames.front();
  EXPECT_EQ(frame.fourcc, static_cast<std::uint32_t>(V4L2_PIX_FMT_YUYV));
  EXPECT_EQ(frame.width, 640);
  EXPECT_EQ(frame.height, 480);
  EXPECT_EQ(frame.bytes_per_line, 640 * 2);
  EXPECT_EQ(frame.bytes.size(), 640u * 480 * 2);
}

// The fake offers GREY only, which the session cannot convert: configure() fails after
// acquire(). The camera must be free again, for the retry and for anyone else.
TEST_F(LibcameraSessionTest, AFailedOpenLeavesTheCameraReleased) {
  test::FakeScript script(
      {{"FAKEV4L2_DEVICE", test::device_for_test()}, {"FAKEV4L2_FORMATS", "grey"}});
  const auto camera = the_camera();
  ASSERT_NE(camera, nullptr);
  const auto open = [&] {
    try {
      LibcameraSession session(camera, LibcameraOptions{.camera = "", .width = 640, .height = 480},
                               [](RawFrame) {});
    } catch (const Error& e) {
      return std::string{e.what()};
    }
    return std::string{"opened"};
  };
  const std::string first = open();
  EXPECT_NE(first.find("offers no pixel format shadescan can convert"), std::string::npos) << first;
  EXPECT_EQ(open(), first);  // the same step fails, not acquire (EBUSY)
  EXPECT_EQ(camera->acquire(), 0);
  EXPECT_EQ(camera->release(), 0);
}

}  // namespace
}  // namespace shadescan
