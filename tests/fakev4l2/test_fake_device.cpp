// The fake's fault script and vb2-like rules, seen through plain system calls in this process
// (which runs with libfakev4l2.so preloaded).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;

bool preloaded() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find("libfakev4l2.so") != std::string::npos) return true;
  }
  return false;
}

class FakeDevice : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!preloaded()) GTEST_SKIP() << "libfakev4l2.so is not preloaded (run via ctest)";
    path = std::string{"/dev/video-fake-"} +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    setenv("FAKEV4L2_DEVICE", path.c_str(), 1);
  }
  void TearDown() override {
    for (const char* name :
         {"FAKEV4L2_DEVICE", "FAKEV4L2_UNPLUG_AFTER", "FAKEV4L2_REPLUG_AFTER_MS"}) {
      unsetenv(name);
    }
  }

  // S_FMT 320x240 YUYV, REQBUFS, mmap, QBUF all, STREAMON.
  void start(int fd, std::vector<void*>& maps, std::size_t& length) {
    v4l2_format format{};
    format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    format.fmt.pix.width = 320;
    format.fmt.pix.height = 240;
    format.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
    ASSERT_EQ(ioctl(fd, VIDIOC_S_FMT, &format), 0);
    v4l2_requestbuffers request{};
    request.count = 3;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    ASSERT_EQ(ioctl(fd, VIDIOC_REQBUFS, &request), 0);
    ASSERT_EQ(request.count, 3u);
    for (unsigned i = 0; i < request.count; ++i) {
      v4l2_buffer buffer{};
      buffer.index = i;
      buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buffer.memory = V4L2_MEMORY_MMAP;
      ASSERT_EQ(ioctl(fd, VIDIOC_QUERYBUF, &buffer), 0);
      length = buffer.length;
      void* map = mmap(nullptr, buffer.length, PROT_READ, MAP_SHARED, fd, buffer.m.offset);
      ASSERT_NE(map, MAP_FAILED);
      maps.push_back(map);
      ASSERT_EQ(ioctl(fd, VIDIOC_QBUF, &buffer), 0);
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    ASSERT_EQ(ioctl(fd, VIDIOC_STREAMON, &type), 0);
  }

  std::string path;
};

int dequeue(int fd, v4l2_buffer& buffer) {
  pollfd ready{fd, POLLIN, 0};
  if (poll(&ready, 1, 2000) != 1) return -1;
  buffer = {};
  buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buffer.memory = V4L2_MEMORY_MMAP;
  return ioctl(fd, VIDIOC_DQBUF, &buffer) == 0 ? 0 : errno;
}

TEST_F(FakeDevice, IsACharacterDeviceOfTheV4l2Major) {
  struct stat info {};
  ASSERT_EQ(stat(path.c_str(), &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
  EXPECT_EQ(major(info.st_rdev), 81u);
}

TEST_F(FakeDevice, DeliversFullYuyvFramesInSequence) {
  const int fd = open(path.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  std::vector<void*> maps;
  std::size_t length = 0;
  start(fd, maps, length);
  for (unsigned expected = 0; expected < 3; ++expected) {
    v4l2_buffer buffer{};
    ASSERT_EQ(dequeue(fd, buffer), 0);
    EXPECT_EQ(buffer.sequence, expected);
    EXPECT_EQ(buffer.bytesused, 320u * 240 * 2);
    EXPECT_TRUE(buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC);
    ASSERT_EQ(ioctl(fd, VIDIOC_QBUF, &buffer), 0);
  }
  // vb2 refuses to free buffers that are still mapped.
  v4l2_requestbuffers none{};
  none.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  none.memory = V4L2_MEMORY_MMAP;
  EXPECT_EQ(ioctl(fd, VIDIOC_REQBUFS, &none), -1);
  EXPECT_EQ(errno, EBUSY);
  for (void* map : maps) munmap(map, length);
  EXPECT_EQ(ioctl(fd, VIDIOC_REQBUFS, &none), 0);
  EXPECT_EQ(close(fd), 0);
}

TEST_F(FakeDevice, UnplugGivesEnodevPollerrAndEnoentUntilReplug) {
  setenv("FAKEV4L2_UNPLUG_AFTER", "2", 1);
  setenv("FAKEV4L2_REPLUG_AFTER_MS", "300", 1);
  const int fd = open(path.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  std::vector<void*> maps;
  std::size_t length = 0;
  start(fd, maps, length);
  v4l2_buffer buffer{};
  ASSERT_EQ(dequeue(fd, buffer), 0);
  ASSERT_EQ(ioctl(fd, VIDIOC_QBUF, &buffer), 0);
  ASSERT_EQ(dequeue(fd, buffer), 0);  // the second frame, then the cable is pulled
  EXPECT_EQ(ioctl(fd, VIDIOC_QBUF, &buffer), -1);
  EXPECT_EQ(errno, ENODEV);
  pollfd ready{fd, POLLIN, 0};
  ASSERT_EQ(poll(&ready, 1, 1000), 1);
  EXPECT_TRUE(ready.revents & POLLERR);
  EXPECT_TRUE(ready.revents & POLLHUP);
  EXPECT_EQ(open(path.c_str(), O_RDWR), -1);
  EXPECT_EQ(errno, ENOENT);
  for (void* map : maps) munmap(map, length);
  EXPECT_EQ(close(fd), 0);
  std::this_thread::sleep_for(350ms);
  const int again = open(path.c_str(), O_RDWR | O_NONBLOCK);
  EXPECT_GE(again, 0);
  close(again);
}

TEST_F(FakeDevice, OtherPathsAreUntouched) {
  const int fd = open("/dev/null", O_RDWR);
  ASSERT_GE(fd, 0);
  v4l2_capability cap{};
  EXPECT_EQ(ioctl(fd, VIDIOC_QUERYCAP, &cap), -1);
  EXPECT_EQ(errno, ENOTTY);
  close(fd);
}

}  // namespace
