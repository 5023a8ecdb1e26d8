// libfakev4l2.so: a UVC-like V4L2 capture device behind the C library, for tests without cameras.
//
// Where it sits: this library is LD_PRELOADed and interposes the *libc entry points* an
// application (or libv4l2, or libcamera) uses to find and talk to a device: open, open64,
// openat, openat64, the fortified __open_2 family, the stat family (the nodes are char devices),
// access and faccessat, realpath, fopen and fopen64 (of the virtual sysfs files), opendir,
// readdir, readdir64, rewinddir, dirfd and closedir (of the media devices directory), socket
// (the uevent netlink socket, see below), close, ioctl, mmap, mmap64, munmap, poll, ppoll,
// select, read, and syscall() (libv4l2's v4l2_open/v4l2_ioctl and libcamera's V4L2 open issue
// raw syscall(SYS_openat/SYS_ioctl/...) instead of the libc wrappers). Calls for any other path
// or fd go to the real libc (dlsym RTLD_NEXT). Code that enters the kernel without libc (inline
// `syscall` instructions, io_uring) bypasses the fake, and so does anything opening the path
// through another name (symlinks, /proc/self/fd).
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
//                                     open fails ENOENT; the media node and sysfs entries too
//   FAKEV4L2_REPLUG_AFTER_MS=T        the path comes back T ms after an unplug (then the frame
//                                     count restarts, so N/T script repeated unplug cycles)
//   FAKEV4L2_STALL_AFTER=N            each open delivers N frames, then no more (poll times
//                                     out) until the device is closed and opened again
//   FAKEV4L2_FIRST_FRAME_MS=T         each stream's first frame comes T ms late (a camera
//                                     settling its exposure)
//   FAKEV4L2_ERROR_AFTER=N            each open delivers N good frames, then every frame has
//                                     V4L2_BUF_FLAG_ERROR (as uvcvideo marks a frame whose USB
//                                     transfer failed) until the device is opened again
//   FAKEV4L2_SHORT_FRAMES=1           every odd-sequence frame has bytesused = half the payload
//   FAKEV4L2_CORRUPT_MJPEG=1          odd-sequence MJPEG frames are damaged: sequence % 4 == 1
//                                     loses its SOI, sequence % 4 == 3 is cut at 60% (no EOI)
//   FAKEV4L2_MJPEG_KEEP_DHT=1         keep the Huffman tables; by default they are stripped, as
//                                     UVC cameras send MJPEG without DHT
//   FAKEV4L2_FAIL_ONCE=s_fmt,reqbufs  each named ioctl fails the first time it is called on the
//                                     device path (once per path and process, whichever open
//                                     calls it; later calls work): s_fmt, try_fmt and streamon
//                                     with EIO, reqbufs with ENOMEM (REQBUFS(0), which frees,
//                                     never fails). For a test of every step of an open failing
//                                     once and the retry succeeding (under libcamera, its
//                                     enumeration's own TRY_FMT takes a try_fmt failure)
// Opened without O_NONBLOCK, DQBUF blocks until a frame is ready, as with a real driver.
// lockf/lockf64 on the media node (libcamera's Camera::acquire locks the media device) lock a
// file every process shares, $TMPDIR/fakev4l2-<device path with / as _>.lock: each process's
// fake node is its own eventfd, and a lock on that would not keep another process out, as a
// real node's lock does. So another process holding the lock is a camera in use (acquire()
// answers EBUSY), without any switch.
//
// The kernel's own conformance suite, `v4l2-compliance -d /dev/video-fake0 -s` (v4l-utils
// 1.22), passes: 52 tests, 0 failures (test_v4l2_ctl.cpp runs it). As a driver does, the fake
// copies each ioctl argument in and out of the caller's memory (a bad pointer is EFAULT), keeps
// per-device state that every open shares (format and rate, the priorities of VIDIOC_G/S_PRIORITY,
// the buffer queue's owner: other opens get EBUSY), and wakes a blocking DQBUF at STREAMOFF. What
// it leaves out, where a real uvcvideo camera differs:
//   VIDIOC_CREATE_BUFS  the one warning: uvcvideo has it, no client of this project uses it
//   USERPTR             "Not Supported" (uvcvideo has it); MMAP, and DMABUF import of the
//                       buffers VIDIOC_EXPBUF exports (dups of the memfds; any mappable fd of
//                       the frame's size is accepted). "DMABUF: Cannot test" without
//                       --expbuf-device, as for uvcvideo
//   controls, events    a camera without controls: QUERYCTRL is EINVAL, no V4L2_EVENT_CTRL
//
// libcamera (0.0.3, Debian 12) finds the camera with its own enumeration (test_cam.cpp runs
// Debian's `cam` against it). libcamera prefers libudev, which needs udevd's database of
// devices; the fake cannot provide that, so it refuses socket(AF_NETLINK, ...,
// NETLINK_KOBJECT_UEVENT) (udev_monitor_new_from_netlink fails) and libcamera falls back to its
// sysfs enumerator, which the fake answers (fake_sysfs.cpp): /sys/subsystem/media/devices lists
// media99 when that directory does not exist, as on current kernels (libcamera reads the first
// of its three candidates that exists, so a real /sys/bus/media is then not read: under the fake
// libcamera sees the fake camera only); /dev/media99 is the media node (fake_media.cpp,
// an eventfd like the video node, so lockf works) with uvcvideo's topology; /sys/dev/char/81:99
// and 120:99 lead to a USB interface 9-1:1.0 whose device has idVendor 1d6b, idProduct fa4e,
// removable, and firmware_node/path (the camera id is built from it). The kernel's name of the
// video node, its DEVNAME, is video99: libcamera opens /dev/video99, which the fake answers
// as FAKEV4L2_DEVICE (an alias, as a udev symlink would be). What differs from a real camera:
//   hotplug             sysfs enumeration has none: libcamera learns of an unplug only from
//                       failing ioctls (the QBUF of the next requeue fails, and libcamera
//                       cancels that buffer), and of a replug only from a new CameraManager,
//                       which is how shadescan's libcamera source recovers under the fake
//   unplug while        the dead node stays readable and DQBUF says ENODEV, so libcamera's
//   streaming           event loop calls DQBUF (and logs its failure) at every turn; a real
//                       node that was unregistered polls POLLERR|POLLHUP|POLLPRI without
//                       POLLIN, which libcamera 0.0.3 ignores (it spins without a word)
//   V4L2 driver name    QUERYCAP says "fakev4l2"; the media node says "uvcvideo", as libcamera's
//                       uvcvideo pipeline handler matches on it
//   media graph         the camera terminal, one processing unit, the video node; no extension
//                       units, and SETUP_LINK is EINVAL (every UVC link is immutable)
//   sysfs               only the entries enumeration reads; /sys/dev/char/81:99/device holds
//                       no media99 directory, so v4l2-compliance does not test the media node
//   udev                a process under the fake cannot use libudev's uevent monitor at all

#include <dirent.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <linux/netlink.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/sysmacros.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "fake_config.hpp"
#include "fake_device.hpp"
#include "fake_media.hpp"
#include "fake_sysfs.hpp"
#include "real_libc.hpp"
#include "user_copy.hpp"

namespace shadescan::fakev4l2 {
namespace {

// The real libc functions, resolved when the fake is loaded rather than at their first call:
// dlsym takes the dynamic loader's lock, and a thread that calls a wrapper for the first time
// while another thread is inside dlopen would deadlock (liblttng-ust, loaded with libcamera,
// opens sockets from a thread its constructor starts, under dlopen). A call before the fake's
// own initialisation resolves the function then.
template <typename Fn>
class Next {
 public:
  constexpr explicit Next(const char* name) : name_(name) {}

  template <typename... Args>
  auto operator()(Args... args) const {
    return get()(args...);
  }

  Fn get() const {
    Fn fn = fn_.load(std::memory_order_acquire);
    if (fn == nullptr) {
      fn = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name_));
      fn_.store(fn, std::memory_order_release);
    }
    return fn;
  }

 private:
  const char* name_;
  mutable std::atomic<Fn> fn_{nullptr};
};

constinit const Next<int (*)(const char*, int, ...)> next_open{"open"};
constinit const Next<int (*)(int, const char*, int, ...)> next_openat{"openat"};
constinit const Next<int (*)(int)> next_close{"close"};
constinit const Next<int (*)(int, unsigned long, ...)> next_ioctl{"ioctl"};
constinit const Next<void* (*)(void*, std::size_t, int, int, int, off_t)> next_mmap{"mmap"};
constinit const Next<int (*)(void*, std::size_t)> next_munmap{"munmap"};
constinit const Next<int (*)(pollfd*, nfds_t, int)> next_poll{"poll"};
constinit const Next<int (*)(int, fd_set*, fd_set*, fd_set*, timeval*)> next_select{"select"};
constinit const Next<ssize_t (*)(int, void*, std::size_t)> next_read{"read"};
constinit const Next<int (*)(int, const char*, struct stat*, int)> next_fstatat{"fstatat"};
constinit const Next<long (*)(long, ...)> next_syscall{"syscall"};
constinit const Next<FILE* (*)(const char*, const char*)> next_fopen{"fopen"};
constinit const Next<FILE* (*)(const char*, const char*)> next_fopen64{"fopen64"};
constinit const Next<int (*)(const char*, int)> next_access{"access"};
constinit const Next<int (*)(int, const char*, int, int)> next_faccessat{"faccessat"};
constinit const Next<char* (*)(const char*, char*)> next_realpath{"realpath"};
constinit const Next<DIR* (*)(const char*)> next_opendir{"opendir"};
constinit const Next<struct dirent64* (*)(DIR*)> next_readdir64{"readdir64"};
constinit const Next<struct dirent* (*)(DIR*)> next_readdir{"readdir"};
constinit const Next<void (*)(DIR*)> next_rewinddir{"rewinddir"};
constinit const Next<int (*)(DIR*)> next_dirfd{"dirfd"};
constinit const Next<int (*)(DIR*)> next_closedir{"closedir"};
constinit const Next<int (*)(int, int, int)> next_socket{"socket"};
constinit const Next<int (*)(int, int, off_t)> next_lockf{"lockf"};
constinit const Next<int (*)(pollfd*, nfds_t, const timespec*, const sigset_t*)> next_ppoll{
    "ppoll"};

// Constant-initialised above (no dynamic initialisation to run late), resolved here.
__attribute__((constructor)) void resolve_next() {
  next_open.get();
  next_openat.get();
  next_close.get();
  next_ioctl.get();
  next_mmap.get();
  next_munmap.get();
  next_poll.get();
  next_select.get();
  next_read.get();
  next_fstatat.get();
  next_syscall.get();
  next_fopen.get();
  next_fopen64.get();
  next_access.get();
  next_faccessat.get();
  next_realpath.get();
  next_opendir.get();
  next_readdir64.get();
  next_readdir.get();
  next_rewinddir.get();
  next_dirfd.get();
  next_closedir.get();
  next_socket.get();
  next_lockf.get();
  next_ppoll.get();
}

struct Mapping {
  std::weak_ptr<FakeDevice> device;
  std::uint32_t offset;
};

// Every fake file and every application mapping of a fake buffer.
struct Registry {
  std::mutex mutex;
  std::map<int, std::shared_ptr<FakeDevice>> devices;
  std::map<int, std::shared_ptr<FakeMedia>> media;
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

std::shared_ptr<FakeMedia> find_media(int fd) {
  if (fd < 0) return nullptr;
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  const auto it = reg.media.find(fd);
  return it == reg.media.end() ? nullptr : it->second;
}

bool is_fake_path(const char* path, const FakeConfig& config) {
  return path != nullptr && !config.device.empty() &&
         (config.device == path || std::strcmp(path, kVideoNode) == 0);
}

bool is_media_path(const char* path) {
  return path != nullptr && std::strcmp(path, kMediaNode) == 0 && fake_active();
}

// A virtual sysfs file's text behind a real fd (a memfd), so read, fstat and fdopen work.
int open_text(const std::string& text, int flags) {
  const int fd = memfd_create("fakev4l2-sysfs", (flags & O_CLOEXEC) ? MFD_CLOEXEC : 0);
  if (fd < 0) return -1;
  if (write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size()) ||
      lseek(fd, 0, SEEK_SET) != 0) {
    real::close(fd);
    return -1;
  }
  return fd;
}

// The media node: an eventfd too (lockf works on it, as libcamera's lock of the media device
// needs), shared nothing with the video node but the plug state.
int open_media(int flags) {
  const FakeConfig config = read_fake_config();
  if (!device_present(config)) {
    errno = ENOENT;
    return -1;
  }
  const int fd = eventfd(0, (flags & O_CLOEXEC) ? EFD_CLOEXEC : 0);
  if (fd < 0) return -1;
  auto media = std::make_shared<FakeMedia>(config);
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  reg.media[fd] = std::move(media);
  return fd;
}

// Returns -2 when the path is not the fake device (caller forwards), else the fd or -1.
int open_fake(const char* path, int flags) {
  if (path == nullptr || std::getenv("FAKEV4L2_DEVICE") == nullptr) return -2;
  if (is_media_path(path)) return open_media(flags);
  bool ours = false;
  if (const auto node = sysfs_lookup(path, &ours)) {
    if (node->directory || (flags & O_ACCMODE) != O_RDONLY) {
      errno = node->directory ? EISDIR : EACCES;
      return -1;
    }
    return open_text(node->content, flags);
  }
  if (ours) return -1;  // errno: ENOENT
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
    if (reg.media.erase(fd) != 0) return real::close(fd);
    const auto it = reg.devices.find(fd);
    if (it == reg.devices.end()) return -2;
    device = std::move(it->second);
    reg.devices.erase(it);
  }
  device.reset();  // stops the producer, frees the driver's side of the buffers
  return real::close(fd);
}

// The kernel's video_usercopy: the argument is copied in (for _IOC_WRITE) and out (for
// _IOC_READ) of the caller's memory, and a pointer that cannot be read or written is EFAULT.
template <typename Target>
int ioctl_fake(const std::shared_ptr<Target>& device, unsigned long request, void* arg) {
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

// What stat says about the fake's paths and fds: the video and media nodes are character
// devices with the fake's numbers (enumeration maps the number to sysfs), the virtual sysfs
// entries are files, directories and (for lstat) links. False: not the fake's, forward.
bool stat_fake(const char* path, int fd, struct stat* out, bool no_follow = false) {
  mode_t mode = S_IFCHR | 0660;
  dev_t rdev = 0;
  if (path != nullptr) {
    if (!fake_active()) return false;
    bool present = true;
    if (is_media_path(path)) {
      present = camera_present();
      rdev = makedev(kMediaMajor, kMediaMinor);
    } else if (const FakeConfig config = read_fake_config(); is_fake_path(path, config)) {
      present = device_present(config);
      rdev = makedev(kVideoMajor, kVideoMinor);
    } else if (no_follow && sysfs_is_link(path)) {
      mode = S_IFLNK | 0777;
    } else {
      bool ours = false;
      const auto node = sysfs_lookup(path, &ours);
      if (!node) return ours;  // ours: errno is ENOENT
      mode = node->directory ? S_IFDIR | 0755 : S_IFREG | 0444;
    }
    if (!present) {
      errno = ENOENT;
      return true;
    }
  } else if (find_device(fd)) {
    rdev = makedev(kVideoMajor, kVideoMinor);
  } else if (find_media(fd)) {
    rdev = makedev(kMediaMajor, kMediaMinor);
  } else {
    return false;
  }
  std::memset(out, 0, sizeof *out);
  out->st_mode = mode;
  out->st_rdev = rdev;
  out->st_nlink = 1;
  out->st_blksize = 4096;
  if (S_ISREG(mode)) out->st_size = 4096;  // what sysfs says of every attribute
  errno = 0;
  return true;
}

FILE* fopen_sysfs(const char* path, const char* mode, bool* ours) {
  const auto node = sysfs_lookup(path, ours);
  if (!node) return nullptr;
  if (node->directory || mode[0] != 'r' || std::strchr(mode, '+') != nullptr) {
    errno = node->directory ? EISDIR : EACCES;
    return nullptr;
  }
  // A real fd (not fmemopen): libstdc++'s ifstream reads the FILE's descriptor directly.
  const int fd = open_text(node->content, O_CLOEXEC);
  if (fd < 0) return nullptr;
  FILE* file = fdopen(fd, "r");
  if (file == nullptr) real::close(fd);
  return file;
}

// The sysfs media device directory the enumeration lists when the kernel has none: the media
// node's entry while the camera is plugged in. Only the fake's own functions see this DIR.
struct FakeDir {
  std::vector<std::string> names;
  std::size_t position = 0;
  dirent64 entry{};

  dirent64* next() {
    if (position >= names.size()) return nullptr;
    std::memset(&entry, 0, sizeof entry);
    entry.d_ino = 1000 + position;
    entry.d_off = static_cast<off64_t>(position + 1);
    entry.d_reclen = sizeof entry;
    const std::string& name = names[position++];
    entry.d_type = name[0] == '.' ? DT_DIR : DT_LNK;  // bus entries are links to the devices
    std::snprintf(entry.d_name, sizeof entry.d_name, "%s", name.c_str());
    return &entry;
  }
};

std::map<DIR*, std::unique_ptr<FakeDir>>& fake_dirs() {
  static auto* dirs = new std::map<DIR*, std::unique_ptr<FakeDir>>;  // never destroyed
  return *dirs;
}

DIR* open_fake_dir() {
  auto dir = std::make_unique<FakeDir>();
  dir->names = {".", ".."};
  if (camera_present()) dir->names.push_back("media99");
  DIR* handle = reinterpret_cast<DIR*>(dir.get());
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  fake_dirs()[handle] = std::move(dir);
  return handle;
}

FakeDir* find_fake_dir(DIR* handle) {
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  const auto it = fake_dirs().find(handle);
  return it == fake_dirs().end() ? nullptr : it->second.get();
}

bool close_fake_dir(DIR* handle) {
  Registry& reg = registry();
  std::lock_guard lock(reg.mutex);
  return fake_dirs().erase(handle) != 0;
}

int stat_result() { return errno == 0 ? 0 : -1; }

mode_t mode_argument(int flags, va_list args) {
  return (flags & (O_CREAT | O_TMPFILE)) ? static_cast<mode_t>(va_arg(args, int)) : 0;
}

}  // namespace

namespace real {

int open(const char* path, int flags, mode_t mode) {
  const auto& fn = next_open;
  return fn(path, flags, mode);
}
int openat(int dirfd, const char* path, int flags, mode_t mode) {
  const auto& fn = next_openat;
  return fn(dirfd, path, flags, mode);
}
int close(int fd) {
  const auto& fn = next_close;
  return fn(fd);
}
int ioctl(int fd, unsigned long request, void* arg) {
  const auto& fn = next_ioctl;
  return fn(fd, request, arg);
}
void* mmap(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset) {
  const auto& fn = next_mmap;
  return fn(addr, length, prot, flags, fd, offset);
}
int munmap(void* addr, std::size_t length) {
  const auto& fn = next_munmap;
  return fn(addr, length);
}
int poll(pollfd* fds, nfds_t count, int timeout) {
  const auto& fn = next_poll;
  return fn(fds, count, timeout);
}
int select(int nfds, fd_set* readfds, fd_set* writefds, fd_set* exceptfds, timeval* timeout) {
  const auto& fn = next_select;
  return fn(nfds, readfds, writefds, exceptfds, timeout);
}
ssize_t read(int fd, void* buffer, std::size_t count) {
  const auto& fn = next_read;
  return fn(fd, buffer, count);
}
int fstatat(int dirfd, const char* path, struct stat* out, int flags) {
  const auto& fn = next_fstatat;
  return fn(dirfd, path, out, flags);
}
long syscall6(long number, long a, long b, long c, long d, long e, long f) {
  const auto& fn = next_syscall;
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
  if (const auto media = find_media(fd)) return ioctl_fake(media, request, arg);
  return real::ioctl(fd, request, arg);
}

// lockf64 is the name libcamera links (glibc's lockf is the same function on 64-bit hosts).
int lockf(int fd, int cmd, off_t length) {
  const auto media = find_media(fd);
  if (!media) return next_lockf(fd, cmd, length);
  if (const int rc = media->lock(cmd, length); rc != 0) {
    errno = -rc;
    return -1;
  }
  return 0;
}
int lockf64(int fd, int cmd, off64_t length) { return lockf(fd, cmd, static_cast<off_t>(length)); }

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
  const auto& fn = next_fopen;
  bool ours = false;
  FILE* fake = fopen_sysfs(path, mode, &ours);
  return fake != nullptr || ours ? fake : fn(path, mode);
}
FILE* fopen64(const char* path, const char* mode) {
  const auto& fn = next_fopen64;
  bool ours = false;
  FILE* fake = fopen_sysfs(path, mode, &ours);
  return fake != nullptr || ours ? fake : fn(path, mode);
}

int access(const char* path, int mode) noexcept {
  const auto& fn = next_access;
  struct stat ignored;
  if (stat_fake(path, -1, &ignored)) return stat_result();
  return fn(path, mode);
}
int faccessat(int dirfd, const char* path, int mode, int flags) noexcept {
  const auto& fn = next_faccessat;
  struct stat ignored;
  // glibc declares path nonnull.
  if (path[0] == '/' && stat_fake(path, -1, &ignored)) return stat_result();
  return fn(dirfd, path, mode, flags);
}

char* realpath(const char* path, char* resolved) noexcept {
  const auto& fn = next_realpath;
  std::optional<std::string> fake;
  bool ours = false;
  if (path != nullptr && fake_active()) {
    struct stat ignored;
    const bool node = is_media_path(path) || is_fake_path(path, read_fake_config());
    if (node && stat_fake(path, -1, &ignored)) {
      ours = true;
      if (stat_result() == 0) fake = path;
    } else if (!node) {
      fake = sysfs_realpath(path, &ours);
    }
  }
  if (!ours) return fn(path, resolved);
  if (!fake) return nullptr;  // errno: ENOENT
  if (resolved == nullptr) return strdup(fake->c_str());
  std::snprintf(resolved, PATH_MAX, "%s", fake->c_str());
  return resolved;
}

DIR* opendir(const char* path) {
  const auto& fn = next_opendir;
  DIR* dir = fn(path);
  if (dir != nullptr || errno != ENOENT || !fake_active() ||
      std::strcmp(path, kMediaDevicesDir) != 0) {
    return dir;
  }
  return open_fake_dir();
}
struct dirent64* readdir64(DIR* dir) {
  const auto& fn = next_readdir64;
  if (FakeDir* fake = find_fake_dir(dir)) return fake->next();
  return fn(dir);
}
// On x86-64 struct dirent is struct dirent64; glibc exports both names.
struct dirent* readdir(DIR* dir) {
  const auto& fn = next_readdir;
  if (FakeDir* fake = find_fake_dir(dir)) return reinterpret_cast<struct dirent*>(fake->next());
  return fn(dir);
}
void rewinddir(DIR* dir) {
  const auto& fn = next_rewinddir;
  if (FakeDir* fake = find_fake_dir(dir)) {
    fake->position = 0;
    return;
  }
  fn(dir);
}
int dirfd(DIR* dir) noexcept {
  const auto& fn = next_dirfd;
  if (find_fake_dir(dir) != nullptr) {
    errno = ENOTSUP;  // no real directory behind it
    return -1;
  }
  return fn(dir);
}
int closedir(DIR* dir) {
  const auto& fn = next_closedir;
  if (close_fake_dir(dir)) return 0;
  return fn(dir);
}

// Without a uevent socket libudev cannot be used, and libcamera enumerates through sysfs,
// which the fake can answer (udev's database of devices it cannot).
int socket(int domain, int type, int protocol) noexcept {
  const auto& fn = next_socket;
  if (domain == AF_NETLINK && protocol == NETLINK_KOBJECT_UEVENT && fake_active()) {
    errno = EPROTONOSUPPORT;
    return -1;
  }
  return fn(domain, type, protocol);
}

int stat(const char* path, struct stat* out) noexcept {
  if (stat_fake(path, -1, out)) return stat_result();
  return real::fstatat(AT_FDCWD, path, out, 0);
}
int lstat(const char* path, struct stat* out) noexcept {
  if (stat_fake(path, -1, out, true)) return stat_result();
  return real::fstatat(AT_FDCWD, path, out, AT_SYMLINK_NOFOLLOW);
}
int fstat(int fd, struct stat* out) noexcept {
  if (stat_fake(nullptr, fd, out)) return stat_result();
  return real::fstatat(fd, "", out, AT_EMPTY_PATH);
}
int fstatat(int dirfd, const char* path, struct stat* out, int flags) noexcept {
  // glibc declares path nonnull.
  if (path[0] == '/' && stat_fake(path, -1, out, (flags & AT_SYMLINK_NOFOLLOW) != 0)) {
    return stat_result();
  }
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

namespace {

// poll and ppoll alike: an unplugged fake device answers at once, with its error events added
// to what the kernel said of the real fds.
bool any_fake_error(const pollfd* fds, nfds_t count) {
  for (nfds_t i = 0; i < count; ++i)
    if (fake_error_events(fds[i].fd) != 0) return true;
  return false;
}

int with_fake_errors(pollfd* fds, nfds_t count, int rc) {
  if (rc < 0) return rc;
  int ready = 0;
  for (nfds_t i = 0; i < count; ++i) {
    if (const short errors = fake_error_events(fds[i].fd)) fds[i].revents |= errors;
    if (fds[i].revents != 0) ++ready;
  }
  return ready;
}

}  // namespace

int poll(pollfd* fds, nfds_t count, int timeout) {
  const bool now = any_fake_error(fds, count);
  return with_fake_errors(fds, count, real::poll(fds, count, now ? 0 : timeout));
}

int ppoll(pollfd* fds, nfds_t count, const timespec* timeout, const sigset_t* mask) {
  const timespec zero{0, 0};
  const bool now = any_fake_error(fds, count);
  return with_fake_errors(fds, count, next_ppoll(fds, count, now ? &zero : timeout, mask));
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
      if (const auto media = find_media(static_cast<int>(a[0]))) {
        return ioctl_fake(media, static_cast<unsigned long>(a[1]), reinterpret_cast<void*>(a[2]));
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
