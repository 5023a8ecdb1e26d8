#pragma once
// One open file of the fake camera's media controller node (/dev/media99): the topology a UVC
// camera's media device reports, for libcamera's enumeration and its uvcvideo pipeline handler.

#include <cstdint>
#include <string>

#include "fake_config.hpp"
#include "fake_device.hpp"

namespace shadescan::fakev4l2 {

class FakeMedia {
 public:
  explicit FakeMedia(const FakeConfig& config);
  ~FakeMedia();
  FakeMedia(const FakeMedia&) = delete;
  FakeMedia& operator=(const FakeMedia&) = delete;

  // `arg` is the fake's copy of the argument (see ioctl_fake); arrays it points to are the
  // caller's memory. 0 or -errno.
  int ioctl(unsigned long request, void* arg);
  // lockf(3) on this file, as libcamera locks the media device while a camera is acquired. A
  // real node's record lock is seen by every process; each process's fake node is its own
  // eventfd, so the lock is taken on a file every process of this device path shares
  // ($TMPDIR/fakev4l2-<path>.lock): another process holding it is a camera in use.
  int lock(int cmd, off_t length);

 private:
  std::string lock_path_;
  int lock_fd_ = -1;  // open while this file holds the lock
  PlugState& plug_;
  std::uint64_t generation_;  // the plug-in this file belongs to: after an unplug, ENODEV
};

}  // namespace shadescan::fakev4l2
