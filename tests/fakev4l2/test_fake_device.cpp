// The fake's fault script and vb2-like rules, seen through plain system calls in this process
// (which runs with libfakev4l2.so preloaded).
#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/media.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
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
    for (const char* name : {"FAKEV4L2_DEVICE", "FAKEV4L2_UNPLUG_AFTER", "FAKEV4L2_REPLUG_AFTER_MS",
                             "FAKEV4L2_FAIL_ONCE"}) {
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

// What libcamera's enumeration and uvcvideo pipeline handler read of the media node.
TEST_F(FakeDevice, MediaNodeDescribesAUvcCamera) {
  struct stat info {};
  ASSERT_EQ(stat("/dev/media99", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
  EXPECT_EQ(major(info.st_rdev), 120u);
  const int fd = open("/dev/media99", O_RDWR);
  ASSERT_GE(fd, 0);
  media_device_info device{};
  ASSERT_EQ(ioctl(fd, MEDIA_IOC_DEVICE_INFO, &device), 0);
  EXPECT_STREQ(device.driver, "uvcvideo");
  EXPECT_STREQ(device.model, "Fake UVC Camera");
  EXPECT_GE(device.media_version, (4u << 16) | (19u << 8));  // G_TOPOLOGY has entity flags
  media_v2_topology topology{};
  ASSERT_EQ(ioctl(fd, MEDIA_IOC_G_TOPOLOGY, &topology), 0);
  ASSERT_EQ(topology.num_entities, 3u);
  ASSERT_EQ(topology.num_interfaces, 1u);
  ASSERT_EQ(topology.num_pads, 4u);
  ASSERT_EQ(topology.num_links, 3u);
  std::vector<media_v2_entity> entities(3);
  std::vector<media_v2_interface> interfaces(1);
  std::vector<media_v2_pad> pads(4);
  std::vector<media_v2_link> links(3);
  topology.ptr_entities = reinterpret_cast<std::uintptr_t>(entities.data());
  topology.ptr_interfaces = reinterpret_cast<std::uintptr_t>(interfaces.data());
  topology.ptr_pads = reinterpret_cast<std::uintptr_t>(pads.data());
  topology.ptr_links = reinterpret_cast<std::uintptr_t>(links.data());
  ASSERT_EQ(ioctl(fd, MEDIA_IOC_G_TOPOLOGY, &topology), 0);
  int defaults = 0;
  std::uint32_t video = 0;
  for (const media_v2_entity& entity : entities) {
    if (entity.flags & MEDIA_ENT_FL_DEFAULT) {
      ++defaults;
      video = entity.id;
      EXPECT_EQ(entity.function, static_cast<std::uint32_t>(MEDIA_ENT_F_IO_V4L));
    }
  }
  EXPECT_EQ(defaults, 1);
  EXPECT_EQ(interfaces[0].intf_type, static_cast<std::uint32_t>(MEDIA_INTF_T_V4L_VIDEO));
  EXPECT_EQ(interfaces[0].devnode.major, 81u);
  EXPECT_EQ(interfaces[0].devnode.minor, 99u);
  int interface_links = 0;
  for (const media_v2_link& link : links) {
    if ((link.flags & MEDIA_LNK_FL_LINK_TYPE) != MEDIA_LNK_FL_INTERFACE_LINK) continue;
    ++interface_links;
    EXPECT_EQ(link.source_id, interfaces[0].id);
    EXPECT_EQ(link.sink_id, video);
  }
  EXPECT_EQ(interface_links, 1);
  topology.num_pads = 1;  // too small an array: ENOSPC, as the kernel says
  EXPECT_EQ(ioctl(fd, MEDIA_IOC_G_TOPOLOGY, &topology), -1);
  EXPECT_EQ(errno, ENOSPC);
  EXPECT_EQ(lockf(fd, F_TLOCK, 0), 0);  // libcamera's lock of the media device
  EXPECT_EQ(close(fd), 0);
}

// The sysfs path from a device number to the USB device, as libcamera walks it.
TEST_F(FakeDevice, SysfsLeadsFromTheNodesToTheUsbDevice) {
  DIR* dir = opendir("/sys/subsystem/media/devices");
  ASSERT_NE(dir, nullptr);
  std::vector<std::string> names;
  while (const dirent* entry = readdir(dir)) names.push_back(entry->d_name);
  EXPECT_EQ(closedir(dir), 0);
  EXPECT_EQ(names, (std::vector<std::string>{".", "..", "media99"}));
  std::ifstream uevent("/sys/dev/char/81:99/uevent");
  std::string text((std::istreambuf_iterator<char>(uevent)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "MAJOR=81\nMINOR=99\nDEVNAME=video99\n");
  EXPECT_EQ(access("/dev/video99", R_OK | W_OK), 0);  // the kernel's name of the node
  char* resolved = realpath("/sys/dev/char/81:99/device", nullptr);
  ASSERT_NE(resolved, nullptr);
  const std::string interface = resolved;
  std::free(resolved);
  EXPECT_EQ(interface, "/sys/devices/platform/fakev4l2_hcd.0/usb9/9-1/9-1:1.0");
  std::ifstream vendor(interface + "/../idVendor");
  std::string id;
  EXPECT_TRUE(std::getline(vendor, id));
  EXPECT_EQ(id, "1d6b");
  struct stat info {};
  EXPECT_EQ(stat((interface + "/../firmware_node/path").c_str(), &info), 0);
  EXPECT_TRUE(S_ISREG(info.st_mode));
  EXPECT_EQ(stat((interface + "/of_node").c_str(), &info), -1);
  EXPECT_EQ(errno, ENOENT);
}

TEST_F(FakeDevice, UnplugTakesTheMediaNodeAndSysfsEntriesToo) {
  setenv("FAKEV4L2_UNPLUG_AFTER", "1", 1);
  const int media = open("/dev/media99", O_RDWR);
  ASSERT_GE(media, 0);
  const int fd = open(path.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  std::vector<void*> maps;
  std::size_t length = 0;
  start(fd, maps, length);
  v4l2_buffer buffer{};
  ASSERT_EQ(dequeue(fd, buffer), 0);  // the first frame, then the cable is pulled
  media_device_info device{};
  EXPECT_EQ(ioctl(media, MEDIA_IOC_DEVICE_INFO, &device), -1);
  EXPECT_EQ(errno, ENODEV);
  EXPECT_EQ(open("/dev/media99", O_RDWR), -1);
  EXPECT_EQ(errno, ENOENT);
  struct stat info {};
  EXPECT_EQ(stat("/sys/dev/char/81:99/uevent", &info), -1);
  EXPECT_EQ(errno, ENOENT);
  EXPECT_EQ(realpath("/sys/dev/char/81:99/device", nullptr), nullptr);
  DIR* dir = opendir("/sys/subsystem/media/devices");
  ASSERT_NE(dir, nullptr);
  int entries = 0;
  while (readdir(dir) != nullptr) ++entries;
  closedir(dir);
  EXPECT_EQ(entries, 2);  // "." and ".."
  for (void* map : maps) munmap(map, length);
  EXPECT_EQ(close(fd), 0);
  EXPECT_EQ(close(media), 0);
}

// libcamera's buffer path: export MMAP buffers as dma-bufs, free them, import the dma-bufs.
TEST_F(FakeDevice, ExportedBuffersAreImportedAndFilled) {
  const int fd = open(path.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  v4l2_requestbuffers request{};
  request.count = 2;
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.memory = V4L2_MEMORY_MMAP;
  ASSERT_EQ(ioctl(fd, VIDIOC_REQBUFS, &request), 0);
  EXPECT_TRUE(request.capabilities & V4L2_BUF_CAP_SUPPORTS_DMABUF);
  std::vector<int> dmabufs;
  for (unsigned i = 0; i < 2; ++i) {
    v4l2_exportbuffer exported{};
    exported.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    exported.index = i;
    exported.flags = O_RDWR | O_CLOEXEC;
    ASSERT_EQ(ioctl(fd, VIDIOC_EXPBUF, &exported), 0);
    dmabufs.push_back(exported.fd);
  }
  request.count = 0;
  ASSERT_EQ(ioctl(fd, VIDIOC_REQBUFS, &request), 0);  // the exports stay valid
  request.count = 2;
  request.memory = V4L2_MEMORY_DMABUF;
  ASSERT_EQ(ioctl(fd, VIDIOC_REQBUFS, &request), 0);
  for (unsigned i = 0; i < 2; ++i) {
    v4l2_buffer buffer{};
    buffer.index = i;
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_DMABUF;
    buffer.m.fd = dmabufs[i];
    ASSERT_EQ(ioctl(fd, VIDIOC_QBUF, &buffer), 0);
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  ASSERT_EQ(ioctl(fd, VIDIOC_STREAMON, &type), 0);
  pollfd ready{fd, POLLIN, 0};
  ASSERT_EQ(poll(&ready, 1, 2000), 1);
  v4l2_buffer buffer{};
  buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buffer.memory = V4L2_MEMORY_DMABUF;
  ASSERT_EQ(ioctl(fd, VIDIOC_DQBUF, &buffer), 0);
  ASSERT_LT(buffer.index, 2u);
  EXPECT_EQ(buffer.m.fd, dmabufs[buffer.index]);
  EXPECT_EQ(buffer.bytesused, 640u * 480 * 2);  // the default format, YUYV 640x480
  struct stat info {};
  ASSERT_EQ(fstat(dmabufs[buffer.index], &info), 0);
  auto* frame = static_cast<unsigned char*>(
      mmap(nullptr, buffer.bytesused, PROT_READ, MAP_SHARED, dmabufs[buffer.index], 0));
  ASSERT_NE(frame, MAP_FAILED);
  unsigned char low = 255, high = 0;
  for (std::size_t i = 0; i < buffer.bytesused; ++i) {
    low = std::min(low, frame[i]);
    high = std::max(high, frame[i]);
  }
  EXPECT_GT(high - low, 100);  // the generated pattern, not the memfd's zeros
  munmap(frame, buffer.bytesused);
  EXPECT_EQ(close(fd), 0);
  for (const int dmabuf : dmabufs) close(dmabuf);
}

}  // namespace

namespace {

int reqbufs(int fd, unsigned count) {
  v4l2_requestbuffers request{};
  request.count = count;
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.memory = V4L2_MEMORY_MMAP;
  return ioctl(fd, VIDIOC_REQBUFS, &request) == 0 ? 0 : errno;
}

int s_fmt(int fd) {
  v4l2_format format{};
  format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  format.fmt.pix.width = 320;
  format.fmt.pix.height = 240;
  format.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
  return ioctl(fd, VIDIOC_S_FMT, &format) == 0 ? 0 : errno;
}

// In a child process: whether lockf(F_TLOCK) of the media node succeeds there (exit 0) or not.
bool child_can_lock_media() {
  const pid_t child = fork();
  if (child == 0) {
    const int fd = open("/dev/media99", O_RDWR);
    _exit(fd >= 0 && lockf(fd, F_TLOCK, 0) == 0 ? 0 : 1);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

TEST_F(FakeDevice, FailOnceFailsEachNamedIoctlOnceForThePath) {
  setenv("FAKEV4L2_FAIL_ONCE", "s_fmt,reqbufs", 1);
  const int fd = open(path.c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  EXPECT_EQ(s_fmt(fd), EIO);
  EXPECT_EQ(s_fmt(fd), 0);
  EXPECT_EQ(reqbufs(fd, 0), 0);  // freeing never fails
  EXPECT_EQ(reqbufs(fd, 4), ENOMEM);
  EXPECT_EQ(reqbufs(fd, 4), 0);
  EXPECT_EQ(reqbufs(fd, 0), 0);
  close(fd);
  const int again = open(path.c_str(), O_RDWR);  // once per path, not per open
  ASSERT_GE(again, 0);
  EXPECT_EQ(s_fmt(again), 0);
  EXPECT_EQ(reqbufs(again, 4), 0);
  EXPECT_EQ(reqbufs(again, 0), 0);
  close(again);
}

// A real media node's lockf is seen by every process; the fake's too (a shared lock file).
TEST_F(FakeDevice, MediaNodeLockKeepsOtherProcessesOut) {
  const int fd = open("/dev/media99", O_RDWR);
  ASSERT_GE(fd, 0);
  EXPECT_TRUE(child_can_lock_media());
  ASSERT_EQ(lockf(fd, F_TLOCK, 0), 0);
  EXPECT_EQ(lockf(fd, F_TLOCK, 0), 0);  // record locks never conflict within one process
  EXPECT_FALSE(child_can_lock_media());
  ASSERT_EQ(lockf(fd, F_ULOCK, 0), 0);
  EXPECT_TRUE(child_can_lock_media());
  ASSERT_EQ(lockf(fd, F_TLOCK, 0), 0);
  close(fd);  // closing the node drops its lock, as the kernel does
  EXPECT_TRUE(child_can_lock_media());
}
