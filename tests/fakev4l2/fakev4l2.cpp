// libfakev4l2.so: a UVC-like V4L2 capture device behind the C library, for tests without cameras.
//
// Where it sits: this library is LD_PRELOADed and interposes the *libc entry points* an
// application (or libv4l2) uses to talk to a device: open, open64, openat, openat64, the
// fortified __open_2 family, the stat family (the node is a char device), fopen of the node's
// sysfs uevent (v4l2-ctl reads it to learn the node's kind), close, ioctl, mmap, mmap64, munmap,
// poll, select, read, and syscall() (libv4l2's v4l2_open/v4l2_ioctl issue raw
// syscall(SYS_openat/SYS_ioctl/...) instead of the libc wrappers). Calls for any other path or fd
// go to the real libc (dlsym RTLD_NEXT). Code that enters the kernel without libc (inline `syscall`
// instructions, io_uring) bypasses the fake, and so does anything opening the path through another
// name (symlinks, /proc/self/fd).
//
// The fake's fd is a real eventfd (EFD_SEMAPHORE) whose count is the number of filled buffers,
// so poll, select and epoll work unmodified; buffers are memfds that the intercepted mmap maps.
// fcntl needs no wrapper: F_GETFL/F_SETFL act on the eventfd itself, and DQBUF blocks or not
// according to its O_NONBLOCK flag, as a driver does.
//
// Environment (read at each open of the device):
//   FAKEV4L2_DEVICE=/dev/video-fake0  the path that becomes the camera (required)
//   FAKEV4L2_FRAMES=DIR               images served in name order, looped, scaled to the
//                                     negotiated size; unset: a generated moving-disc pattern
//   FAKEV4L2_FORMATS=yuyv,mjpeg       formats in ENUM_FMT order (also "grey"); sizes are
//                                     320x240, 640x480, 1280x720; rates 60/30/15/10/5 fps
//   FAKEV4L2_UNPLUG_AFTER=N           after the N-th dequeued frame of a plug-in the device is
//                                     gone: ioctls and mmap fail ENODEV, poll says POLLERR|POLLHUP,
//                                     open fails ENOENT
//   FAKEV4L2_REPLUG_AFTER_MS=T        the path comes back T ms after an unplug (then the frame
//                                     count restarts, so N/T script repeated unplug cycles)
//   FAKEV4L2_STALL_AFTER=N            each open delivers N frames, then no more (poll times
//                                     out) until the device is closed and opened again
//   FAKEV4L2_SHORT_FRAMES=1           every odd-sequence frame has bytesused = half the payload
//   FAKEV4L2_CORRUPT_MJPEG=1          odd-sequence MJPEG frames are damaged: sequence % 4 == 1
//                                     loses its SOI, sequence % 4 == 3 is cut at 60% (no EOI)
//   FAKEV4L2_MJPEG_KEEP_DHT=1         keep the Huffman tables; by default they are stripped, as
//                                     UVC cameras send MJPEG without DHT
// Opened without O_NONBLOCK, DQBUF blocks until a frame is ready, as with a real driver.
//
// The kernel's own conformance suite, `v4l2-compliance -d /dev/video-fake0 -s` (v4l-utils
// 1.22), passes: 54 tests, 0 failures (test_v4l2_ctl.cpp runs it). As a driver does, the fake
// copies each ioctl argument in and out of the caller's memory (a bad pointer is EFAULT), keeps
// per-device state that every open shares (format and rate, the priorities of VIDIOC_G/S_PRIORITY,
// the buffer queue's owner: other opens get EBUSY), and wakes a blocking DQBUF at STREAMOFF. What
// it leaves out, where a real uvcvideo camera differs:
//   VIDIOC_CREATE_BUFS  the one warning: uvcvideo has it, no client of this project uses it
//   USERPTR, DMABUF     "Not Supported" (uvcvideo has both), MMAP only
//   controls, events    a camera without controls: QUERYCTRL is EINVAL, no V4L2_EVENT_CTRL

#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/select.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/sysmacros.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "fake_config.hpp"
#include "fake_device.hpp"
#include "real_libc.hpp"

namespace shadescan::fakev4l2 {
namespace {

template <typename Fn>
Fn next_symbol(const char* name) {
  return reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name));
}

struct Mapping {
  std::weak_ptr<FakeDevice> device;
  std::uint32_t offset;
};

// Every fake file and every application mapping of a fake buffer.
struct Registry {
  std::mutex mutex;
  std::map<int, std::shared_ptr<FakeDevice>> devices;
  std::map<void*, Mapping> mappings;
};

Registry& registry() {
  static Registry* instance = new Registry;  // never destroyed: atexit order must not matter
  return *instance;
}

std::shared_ptr<FakeDevice> find_device(int fd) {
  if (fd < 0) return nullptr;
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  const auto it = reg.devices.find(fd);
  return it == reg.devices.end() ? nullptr : it->second;
}

bool is_fake_path(const char* path, const FakeConfig& config) {
  return path != nullptr && !config.device.empty() && config.device == path;
}

// Returns -2 when the path is not the fake device (caller forwards), else the fd or -1.
int open_fake(const char* path, int flags) {
  if (path == nullptr || std::getenv("FAKEV4L2_DEVICE") == nullptr) return -2;
  FakeConfig config = read_fake_config();
  if (!is_fake_path(path, config)) return -2;
  if (!device_present(config)) {
    errno = ENOENT;
    return -1;
  }
  int efd_flags = EFD_SEMAPHORE;
  if (flags & O_NONBLOCK) efd_flags |= EFD_NONBLOCK;
  if (flags & O_CLOEXEC) efd_flags |= EFD_CLOEXEC;
  const int fd = eventfd(0, efd_flags);
  if (fd < 0) return -1;
  auto device = std::make_shared<FakeDevice>(fd, std::move(config));
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  reg.devices[fd] = std::move(device);
  return fd;
}

int close_fake(int fd) {
  std::shared_ptr<FakeDevice> device;
  {
    Registry& reg = registry();
    std::lock_guard lock(reg.mutex);
    const auto it = reg.devices.find(fd);
    if (it == reg.devices.end()) return -2;
    device = std::move(it->second);
    reg.devices.erase(it);
  }
  device.reset();  // stops the producer, frees the driver's side of the buffers
  return real::close(fd);
}

// The kernel's video_usercopy: the argument is copied in (for _IOC_WRITE) and out (for
// _IOC_READ) of the caller's memory, and a pointer that cannot be read or written is EFAULT, not
// a crash inside the driver (v4l2-compliance passes NULL on purpose). process_vm_readv and
// process_vm_writev are the copies that fail with EFAULT as copy_from_user does.
int user_copy(void* to, const void* from, std::size_t size, bool in) {
  iovec local{in ? to : const_cast<void*>(from), size};
  iovec remote{in ? const_cast<void*>(from) : to, size};
  const int saved = errno;
  const ssize_t n = in ? process_vm_readv(getpid(), &local, 1, &remote, 1, 0)
                       : process_vm_writev(getpid(), &local, 1, &remote, 1, 0);
  const int why = errno;
  errno = saved;
  if (n == static_cast<ssize_t>(size)) return 0;
  if (n < 0 && why != EFAULT && remote.iov_base != nullptr) {
    // A sandbox without these calls (seccomp, ENOSYS): a plain copy, NULL still refused.
    std::memcpy(to, from, size);
    return 0;
  }
  return -EFAULT;
}

int ioctl_fake(const std::shared_ptr<FakeDevice>& device, unsigned long request, void* arg) {
  const std::size_t size = _IOC_SIZE(request);
  alignas(16) unsigned char copy[1024] = {};
  int rc = 0;
  if (size > sizeof copy) {
    rc = -ENOTTY;  // no V4L2 argument is this large: not an ioctl of a video node
  } else if (size > 0) {
    if (_IOC_DIR(request) & _IOC_WRITE) rc = user_copy(copy, arg, size, true);
    if (rc == 0) rc = device->ioctl(request, copy);
    // The kernel copies out even when the handler failed: ENUM_* callers read back the index.
    if (_IOC_DIR(request) & _IOC_READ) {
      if (const int out = user_copy(arg, copy, size, false); out != 0 && rc == 0) rc = out;
    }
  } else {
    rc = device->ioctl(request, arg);
  }
  if (rc < 0) {
    errno = -rc;
    return -1;
  }
  return 0;
}

void* mmap_fake(const std::shared_ptr<FakeDevice>& device, void* addr, std::size_t length, int prot,
                int flags, off_t offset) {
  void* mapped = device->map_buffer(addr, length, prot, flags, offset);
  if (mapped == nullptr) return MAP_FAILED;
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  reg.mappings[mapped] = Mapping{device, static_cast<std::uint32_t>(offset)};
  return mapped;
}

void note_munmap(void* addr) {
  std::shared_ptr<FakeDevice> device;
  std::uint32_t offset = 0;
  {
    Registry& reg = registry();
    std::lock_guard lock(reg.mutex);
    const auto it = reg.mappings.find(addr);
    if (it == reg.mappings.end()) return;
    device = it->second.device.lock();
    offset = it->second.offset;
    reg.mappings.erase(it);
  }
  if (device) device->unmapped(offset);
}

short fake_error_events(int fd) {
  const auto device = find_device(fd);
  return device ? device->error_events() : 0;
}

// What stat says about the device node: a character device of the V4L2 major (81).
bool stat_fake(const char* path, int fd, struct stat* out) {
  if (path != nullptr) {
    if (std::getenv("FAKEV4L2_DEVICE") == nullptr) return false;
    const FakeConfig config = read_fake_config();
    if (!is_fake_path(path, config)) return false;
    if (!device_present(config)) {
      errno = ENOENT;
      return true;
    }
  } else if (!find_device(fd)) {
    return false;
  }
  std::memset(out, 0, sizeof *out);
  out->st_mode = S_IFCHR | 0660;
  out->st_rdev = makedev(81, 99);
  out->st_nlink = 1;
  out->st_blksize = 4096;
  errno = 0;
  return true;
}

// v4l2-ctl learns a node's kind from sysfs (mi_media_detect_type reads DEVNAME from uevent).
constexpr char kUeventPath[] = "/sys/dev/char/81:99/uevent";
constexpr char kUevent[] = "MAJOR=81\nMINOR=99\nDEVNAME=video99\n";

bool is_fake_uevent(const char* path) {
  return path != nullptr && std::getenv("FAKEV4L2_DEVICE") != nullptr &&
         std::strcmp(path, kUeventPath) == 0;
}

// A real fd (not fmemopen): libstdc++'s ifstream reads the FILE's descriptor directly.
FILE* open_uevent() {
  const int fd = memfd_create("fakev4l2-uevent", MFD_CLOEXEC);
  if (fd < 0) return nullptr;
  if (write(fd, kUevent, sizeof kUevent - 1) != static_cast<ssize_t>(sizeof kUevent - 1) ||
      lseek(fd, 0, SEEK_SET) != 0) {
    real::close(fd);
    return nullptr;
  }
  FILE* file = fdopen(fd, "r");
  if (file == nullptr) real::close(fd);
  return file;
}

int stat_result() { return errno == 0 ? 0 : -1; }

mode_t mode_argument(int flags, va_list args) {
  return (flags & (O_CREAT | O_TMPFILE)) ? static_cast<mode_t>(va_arg(args, int)) : 0;
}

}  // namespace

namespace real {

int open(const char* path, int flags, mode_t mode) {
  static const auto fn = next_symbol<int (*)(const char*, int, ...)>("open");
  return fn(path, flags, mode);
}
int openat(int dirfd, const char* path, int flags, mode_t mode) {
  static const auto fn = next_symbol<int (*)(int, const char*, int, ...)>("openat");
  return fn(dirfd, path, flags, mode);
}
int close(int fd) {
  static const auto fn = next_symbol<int (*)(int)>("close");
  return fn(fd);
}
int ioctl(int fd, unsigned long request, void* arg) {
  static const auto fn = next_symbol<int (*)(int, unsigned long, ...)>("ioctl");
  return fn(fd, request, arg);
}
void* mmap(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset) {
  static const auto fn = next_symbol<void* (*)(void*, std::size_t, int, int, int, off_t)>("mmap");
  return fn(addr, length, prot, flags, fd, offset);
}
int munmap(void* addr, std::size_t length) {
  static const auto fn = next_symbol<int (*)(void*, std::size_t)>("munmap");
  return fn(addr, length);
}
int poll(pollfd* fds, nfds_t count, int timeout) {
  static const auto fn = next_symbol<int (*)(pollfd*, nfds_t, int)>("poll");
  return fn(fds, count, timeout);
}
int select(int nfds, fd_set* readfds, fd_set* writefds, fd_set* exceptfds, timeval* timeout) {
  static const auto fn = next_symbol<int (*)(int, fd_set*, fd_set*, fd_set*, timeval*)>("select");
  return fn(nfds, readfds, writefds, exceptfds, timeout);
}
ssize_t read(int fd, void* buffer, std::size_t count) {
  static const auto fn = next_symbol<ssize_t (*)(int, void*, std::size_t)>("read");
  return fn(fd, buffer, count);
}
int fstatat(int dirfd, const char* path, struct stat* out, int flags) {
  static const auto fn = next_symbol<int (*)(int, const char*, struct stat*, int)>("fstatat");
  return fn(dirfd, path, out, flags);
}
long syscall6(long number, long a, long b, long c, long d, long e, long f) {
  static const auto fn = next_symbol<long (*)(long, ...)>("syscall");
  return fn(number, a, b, c, d, e, f);
}

}  // namespace real
}  // namespace shadescan::fakev4l2

using namespace shadescan::fakev4l2;

namespace {

int open_common(const char* path, int flags, mode_t mode) {
  const int fake = open_fake(path, flags);
  return fake != -2 ? fake : real::open(path, flags, mode);
}

int openat_common(int dirfd, const char* path, int flags, mode_t mode) {
  const int fake = open_fake(path, flags);  // the device is named by an absolute path
  return fake != -2 ? fake : real::openat(dirfd, path, flags, mode);
}

void* mmap_common(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset) {
  if (const auto device = find_device(fd))
    return mmap_fake(device, addr, length, prot, flags, offset);
  return real::mmap(addr, length, prot, flags, fd, offset);
}

}  // namespace

// The interposed symbols are the only ones the library exports.
#pragma GCC visibility push(default)
extern "C" {

int open(const char* path, int flags, ...) {
  va_list args;
  va_start(args, flags);
  const mode_t mode = mode_argument(flags, args);
  va_end(args);
  return open_common(path, flags, mode);
}

int open64(const char* path, int flags, ...) {
  va_list args;
  va_start(args, flags);
  const mode_t mode = mode_argument(flags, args);
  va_end(args);
  return open_common(path, flags, mode);
}

int openat(int dirfd, const char* path, int flags, ...) {
  va_list args;
  va_start(args, flags);
  const mode_t mode = mode_argument(flags, args);
  va_end(args);
  return openat_common(dirfd, path, flags, mode);
}

int openat64(int dirfd, const char* path, int flags, ...) {
  va_list args;
  va_start(args, flags);
  const mode_t mode = mode_argument(flags, args);
  va_end(args);
  return openat_common(dirfd, path, flags, mode);
}

int __open_2(const char* path, int flags) { return open_common(path, flags, 0); }
int __open64_2(const char* path, int flags) { return open_common(path, flags, 0); }
int __openat_2(int dirfd, const char* path, int flags) {
  return openat_common(dirfd, path, flags, 0);
}
int __openat64_2(int dirfd, const char* path, int flags) {
  return openat_common(dirfd, path, flags, 0);
}

int close(int fd) {
  const int fake = close_fake(fd);
  return fake != -2 ? fake : real::close(fd);
}

int ioctl(int fd, unsigned long request, ...) noexcept {
  va_list args;
  va_start(args, request);
  void* arg = va_arg(args, void*);
  va_end(args);
  if (const auto device = find_device(fd)) return ioctl_fake(device, request, arg);
  return real::ioctl(fd, request, arg);
}

void* mmap(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset) noexcept {
  return mmap_common(addr, length, prot, flags, fd, offset);
}

void* mmap64(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset) noexcept {
  return mmap_common(addr, length, prot, flags, fd, offset);
}

int munmap(void* addr, std::size_t length) noexcept {
  const int rc = real::munmap(addr, length);
  if (rc == 0) note_munmap(addr);
  return rc;
}

FILE* fopen(const char* path, const char* mode) {
  static const auto fn = next_symbol<FILE* (*)(const char*, const char*)>("fopen");
  return is_fake_uevent(path) ? open_uevent() : fn(path, mode);
}
FILE* fopen64(const char* path, const char* mode) {
  static const auto fn = next_symbol<FILE* (*)(const char*, const char*)>("fopen64");
  return is_fake_uevent(path) ? open_uevent() : fn(path, mode);
}

int stat(const char* path, struct stat* out) noexcept {
  if (stat_fake(path, -1, out)) return stat_result();
  return real::fstatat(AT_FDCWD, path, out, 0);
}
int lstat(const char* path, struct stat* out) noexcept {
  if (stat_fake(path, -1, out)) return stat_result();
  return real::fstatat(AT_FDCWD, path, out, AT_SYMLINK_NOFOLLOW);
}
int fstat(int fd, struct stat* out) noexcept {
  if (stat_fake(nullptr, fd, out)) return stat_result();
  return real::fstatat(fd, "", out, AT_EMPTY_PATH);
}
int fstatat(int dirfd, const char* path, struct stat* out, int flags) noexcept {
  // glibc declares path nonnull.
  if (path[0] == '/' && stat_fake(path, -1, out)) return stat_result();
  if ((flags & AT_EMPTY_PATH) && path[0] == '\0' && stat_fake(nullptr, dirfd, out)) {
    return stat_result();
  }
  return real::fstatat(dirfd, path, out, flags);
}
// On x86-64 struct stat64 is struct stat; glibc exports both names.
int stat64(const char* path, struct stat64* out) noexcept {
  return stat(path, reinterpret_cast<struct stat*>(out));
}
int lstat64(const char* path, struct stat64* out) noexcept {
  return lstat(path, reinterpret_cast<struct stat*>(out));
}
int fstat64(int fd, struct stat64* out) noexcept {
  return fstat(fd, reinterpret_cast<struct stat*>(out));
}
int fstatat64(int dirfd, const char* path, struct stat64* out, int flags) noexcept {
  return fstatat(dirfd, path, reinterpret_cast<struct stat*>(out), flags);
}

ssize_t read(int fd, void* buffer, std::size_t count) {
  if (find_device(fd)) {
    errno = EINVAL;  // no V4L2_CAP_READWRITE: streaming I/O only, like most UVC drivers
    return -1;
  }
  return real::read(fd, buffer, count);
}

int poll(pollfd* fds, nfds_t count, int timeout) {
  bool any_error = false;
  for (nfds_t i = 0; i < count; ++i) any_error |= fake_error_events(fds[i].fd) != 0;
  const int rc = real::poll(fds, count, any_error ? 0 : timeout);
  if (rc < 0) return rc;
  int ready = 0;
  for (nfds_t i = 0; i < count; ++i) {
    if (const short errors = fake_error_events(fds[i].fd)) fds[i].revents |= errors;
    if (fds[i].revents != 0) ++ready;
  }
  return ready;
}

int select(int nfds, fd_set* readfds, fd_set* writefds, fd_set* exceptfds, timeval* timeout) {
  bool any_error = false;
  for (int fd = 0; fd < nfds; ++fd) {
    const bool watched =
        (readfds && FD_ISSET(fd, readfds)) || (exceptfds && FD_ISSET(fd, exceptfds));
    any_error |= watched && fake_error_events(fd) != 0;
  }
  fd_set read_in{}, except_in{};
  if (readfds) read_in = *readfds;
  if (exceptfds) except_in = *exceptfds;
  timeval zero{0, 0};
  const int rc = real::select(nfds, readfds, writefds, exceptfds, any_error ? &zero : timeout);
  if (rc < 0 || !any_error) return rc;
  // A failed device is readable and exceptional, so the caller's DQBUF learns the error.
  for (int fd = 0; fd < nfds; ++fd) {
    if (fake_error_events(fd) == 0) continue;
    if (readfds && FD_ISSET(fd, &read_in)) FD_SET(fd, readfds);
    if (exceptfds && FD_ISSET(fd, &except_in)) FD_SET(fd, exceptfds);
  }
  int ready = 0;
  for (int fd = 0; fd < nfds; ++fd) {
    ready += (readfds && FD_ISSET(fd, readfds)) + (writefds && FD_ISSET(fd, writefds)) +
             (exceptfds && FD_ISSET(fd, exceptfds));
  }
  return ready;
}

long syscall(long number, ...) noexcept {
  va_list args;
  va_start(args, number);
  long a[6];
  for (long& value : a) value = va_arg(args, long);
  va_end(args);
  switch (number) {
    case SYS_open: {
      const int fake = open_fake(reinterpret_cast<const char*>(a[0]), static_cast<int>(a[1]));
      if (fake != -2) return fake;
      break;
    }
    case SYS_openat: {
      const int fake = open_fake(reinterpret_cast<const char*>(a[1]), static_cast<int>(a[2]));
      if (fake != -2) return fake;
      break;
    }
    case SYS_close: {
      const int fake = close_fake(static_cast<int>(a[0]));
      if (fake != -2) return fake;
      break;
    }
    case SYS_ioctl:
      if (const auto device = find_device(static_cast<int>(a[0]))) {
        return ioctl_fake(device, static_cast<unsigned long>(a[1]), reinterpret_cast<void*>(a[2]));
      }
      break;
    case SYS_mmap:
      if (const auto device = find_device(static_cast<int>(a[4]))) {
        return reinterpret_cast<long>(
            mmap_fake(device, reinterpret_cast<void*>(a[0]), static_cast<std::size_t>(a[1]),
                      static_cast<int>(a[2]), static_cast<int>(a[3]), static_cast<off_t>(a[5])));
      }
      break;
    case SYS_munmap: {
      const long rc = real::syscall6(number, a[0], a[1], a[2], a[3], a[4], a[5]);
      if (rc == 0) note_munmap(reinterpret_cast<void*>(a[0]));
      return rc;
    }
    case SYS_read:
      if (find_device(static_cast<int>(a[0]))) {
        errno = EINVAL;
        return -1;
      }
      break;
    default:
      break;
  }
  return real::syscall6(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

}  // extern "C"
#pragma GCC visibility pop
