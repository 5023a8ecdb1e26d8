// LibcameraSession against the fake camera, found by libcamera's own enumeration (the fake's
// sysfs and media node; see tests/fakev4l2/fakev4l2.cpp): it streams the camera's frames, and
// an open that fails at any step (acquire, configure, buffer allocation, start) leaves nothing
// acquired and no file open, and the next attempt streams. The steps fail at the device: an
// ioctl the fake fails once (FAKEV4L2_FAIL_ONCE), or another process (Debian's cam) holding
// the camera. The fake is preloaded into this process (tests/fakev4l2/preload_main.cpp).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <functional>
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

  // Opens a session and waits for 3 frames: "streamed", "no frames", or the open's error.
  static std::string attempt(const std::shared_ptr<libcamera::Camera>& camera) {
    std::mutex mutex;
    std::condition_variable arrived;
    int frames = 0;
    try {
      LibcameraSession session(camera, LibcameraOptions{.camera = "", .width = 640, .height = 480},
                               [&](RawFrame) {
                                 std::lock_guard lock(mutex);
                                 ++frames;
                                 arrived.notify_all();
                               });
      std::unique_lock lock(mutex);
      // A hang guard, not a timing requirement: 3 frames take 0.1 s at the fake's 30 fps.
      return arrived.wait_for(lock, 10s, [&] { return frames >= 3; }) ? "streamed" : "no frames";
    } catch (const Error& e) {
      return e.what();
    }
  }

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

// Streams until `frames` frames, then until `until` holds (or 10 s), then ends the session.
void stream_then_close(const std::shared_ptr<libcamera::Camera>& camera, int frames,
                       const std::function<bool(const LibcameraSession&)>& until) {
  std::atomic<int> seen{0};
  LibcameraSession session(camera, LibcameraOptions{.camera = "", .width = 640, .height = 480},
                           [&](RawFrame) { ++seen; });
  EXPECT_TRUE(test::eventually([&] { return seen >= frames && until(session); }, 10s))
      << seen << " frames";
  EXPECT_EQ(seen, frames);
}

// An unplug libcamera hears nothing of (sysfs enumeration): the requeue after the last frame
// is refused, and the session must not call Camera::stop() (its STREAMOFF fails, and
// libcamera 0.0.3 then aborts the process on its queued requests). The camera is left running,
// for the manager's end; this process surviving the destructor is the test.
TEST_F(LibcameraSessionTest, AnUnpluggedCameraIsLeftRunningNotStopped) {
  test::FakeScript script(
      {{"FAKEV4L2_DEVICE", test::device_for_test()}, {"FAKEV4L2_UNPLUG_AFTER", "5"}});
  const auto camera = the_camera();
  ASSERT_NE(camera, nullptr);
  stream_then_close(camera, 5, [](const LibcameraSession& s) { return s.buffer_refused(); });
  EXPECT_EQ(camera->acquire(), -EBUSY);  // still running: only its manager's end frees it
}

// A camera that stops sending but is still there is stopped and released properly: the probe's
// QBUF works, so the session knows the device is alive.
TEST_F(LibcameraSessionTest, AStalledCameraIsStoppedAndReleased) {
  test::FakeScript script(
      {{"FAKEV4L2_DEVICE", test::device_for_test()}, {"FAKEV4L2_STALL_AFTER", "5"}});
  const auto camera = the_camera();
  ASSERT_NE(camera, nullptr);
  const int fds = test::open_fd_count();
  stream_then_close(camera, 5, [](const LibcameraSession& s) {
    return std::chrono::steady_clock::now() - s.last_frame() > 300ms && !s.buffer_refused();
  });
  EXPECT_EQ(test::open_fd_count(), fds);
  EXPECT_EQ(camera->acquire(), 0);
  EXPECT_EQ(camera->release(), 0);
}

struct FailingStep {
  const char* fail_once;  // FAKEV4L2_FAIL_ONCE
  const char* error;      // what the session's error names
};

class LibcameraSessionStepFails : public LibcameraSessionTest,
                                  public ::testing::WithParamInterface<FailingStep> {};

TEST_P(LibcameraSessionStepFails, OnceAndTheRetryStreams) {
  test::FakeScript script(
      {{"FAKEV4L2_DEVICE", test::device_for_test()}, {"FAKEV4L2_FAIL_ONCE", GetParam().fail_once}});
  const auto camera = the_camera();
  ASSERT_NE(camera, nullptr);
  const int fds = test::open_fd_count();
  const std::string first = attempt(camera);
  EXPECT_NE(first.find(GetParam().error), std::string::npos) << first;
  EXPECT_EQ(test::open_fd_count(), fds) << "the failed open left files open";
  EXPECT_EQ(attempt(camera), "streamed");
  EXPECT_EQ(test::open_fd_count(), fds);
  EXPECT_EQ(camera->acquire(), 0);  // released by both sessions
  EXPECT_EQ(camera->release(), 0);
}

INSTANTIATE_TEST_SUITE_P(
    EachStep, LibcameraSessionStepFails,
    // try_fmt is not among them: libcamera's enumeration calls TRY_FMT first and takes the failure.
    ::testing::Values(FailingStep{"s_fmt", "configure: Input/output error"},
                      FailingStep{"reqbufs", "allocate buffers: Cannot allocate memory"},
                      FailingStep{"streamon", "start: Input/output error"}),
    [](const auto& info) { return std::string{info.param.fail_once}; });

// The fake's media node lock is shared by every process of one device path (see fakev4l2.cpp).
std::string lock_file(const std::string& device) {
  const char* tmp = std::getenv("TMPDIR");
  std::string name = device;
  std::replace(name.begin(), name.end(), '/', '_');
  return std::string{tmp != nullptr && *tmp != '\0' ? tmp : "/tmp"} + "/fakev4l2-" + name + ".lock";
}

bool locked_by_another_process(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct flock range {};
  range.l_type = F_WRLCK;
  range.l_whence = SEEK_SET;
  const bool locked = fcntl(fd, F_GETLK, &range) == 0 && range.l_type != F_UNLCK;
  ::close(fd);  // this process holds no lock on it yet: closing releases nothing
  return locked;
}

// Another libcamera process (Debian's cam, capturing under the same fake script) has the
// camera: acquire() fails (EBUSY) with nothing left behind, and once cam is gone it works.
TEST_F(LibcameraSessionTest, AcquireFailsWhileAnotherProcessHasTheCameraThenWorks) {
  if (std::system("command -v cam > /dev/null") != 0) GTEST_SKIP() << "no cam (libcamera-tools)";
  const std::string device = test::device_for_test();
  test::FakeScript script({{"FAKEV4L2_DEVICE", device}});
  const auto camera = the_camera();
  ASSERT_NE(camera, nullptr);
  const pid_t cam = fork();
  if (cam == 0) {  // inherits LD_PRELOAD and the script
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execlp("cam", "cam", "-c", "1", "--capture=3000", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(cam, 0);
  const bool held =
      test::eventually([&] { return locked_by_another_process(lock_file(device)); }, 20s);
  const int fds = test::open_fd_count();
  const std::string first = held ? attempt(camera) : "cam never acquired the camera";
  kill(cam, SIGKILL);
  waitpid(cam, nullptr, 0);
  EXPECT_NE(first.find("acquire: Device or resource busy"), std::string::npos) << first;
  EXPECT_EQ(test::open_fd_count(), fds);
  EXPECT_EQ(attempt(camera), "streamed");
}

}  // namespace
}  // namespace shadescan
