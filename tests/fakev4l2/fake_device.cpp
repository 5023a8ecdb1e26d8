#include "fake_device.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>

#include "real_libc.hpp"

namespace shadescan::fakev4l2 {
namespace {

struct Size {
  int width;
  int height;
};
constexpr Size kSizes[] = {{320, 240}, {640, 480}, {1280, 720}};
constexpr int kRates[] = {60, 30, 15, 10, 5};

const char* describe_format(std::uint32_t fourcc) {
  switch (fourcc) {
    case V4L2_PIX_FMT_YUYV:
      return "YUYV 4:2:2";
    case V4L2_PIX_FMT_MJPEG:
      return "Motion-JPEG";
    default:
      return "8-bit Greyscale";
  }
}

std::size_t page_rounded(std::size_t length) {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  return (length + page - 1) / page * page;
}

void copy_name(unsigned char* out, std::size_t size, const char* text) {
  std::memset(out, 0, size);
  std::strncpy(reinterpret_cast<char*>(out), text, size - 1);
}

}  // namespace

PlugState& plug_state(const std::string& path) {
  static std::mutex mutex;
  static auto* states = new std::map<std::string, PlugState>;  // never destroyed: see registry
  std::lock_guard lock(mutex);
  return (*states)[path];  // std::map never moves its elements
}

bool device_present(const FakeConfig& config) {
  PlugState& plug = plug_state(config.device);
  std::lock_guard lock(plug.mutex);
  if (!plug.unplugged) return true;
  if (!config.replug_after_ms) return false;
  const auto back = plug.unplugged_at + std::chrono::milliseconds(*config.replug_after_ms);
  if (std::chrono::steady_clock::now() < back) return false;
  plug.unplugged = false;
  plug.frames_this_plug = 0;
  return true;
}

FakeBuffer::FakeBuffer(std::size_t size, std::uint32_t cookie) : length(size), offset(cookie) {
  memfd = memfd_create("fakev4l2-buffer", MFD_CLOEXEC);
  if (memfd < 0 || ftruncate(memfd, static_cast<off_t>(page_rounded(length))) != 0) {
    std::perror("fakev4l2: buffer");
    std::abort();  // a test fixture without memory cannot pretend to be a camera
  }
  void* mapped =
      real::mmap(nullptr, page_rounded(length), PROT_READ | PROT_WRITE, MAP_SHARED, memfd, 0);
  if (mapped == MAP_FAILED) {
    std::perror("fakev4l2: buffer mmap");
    std::abort();
  }
  data = static_cast<unsigned char*>(mapped);
  this->mapped = page_rounded(length);
}

FakeBuffer::~FakeBuffer() { detach(); }

void FakeBuffer::detach() {
  if (data != nullptr) real::munmap(data, mapped);
  if (memfd >= 0) real::close(memfd);
  data = nullptr;
  mapped = 0;
  memfd = -1;
}

int FakeBuffer::attach(int fd, std::size_t needed) {
  struct stat wanted {};
  if (fd < 0 || fstat(fd, &wanted) != 0) return -EINVAL;
  struct stat current {};
  if (memfd >= 0 && fstat(memfd, &current) == 0 && current.st_ino == wanted.st_ino &&
      current.st_dev == wanted.st_dev) {
    dmabuf_fd = fd;
    return 0;
  }
  // A dma-buf's size is its file's size (st_size of a memfd, lseek(SEEK_END) of a real one).
  const auto size = static_cast<std::size_t>(wanted.st_size);
  if (size < needed) return -EINVAL;
  const int held = fcntl(fd, F_DUPFD_CLOEXEC, 0);
  if (held < 0) return -EINVAL;
  void* memory = real::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, held, 0);
  if (memory == MAP_FAILED) {
    real::close(held);
    return -EINVAL;
  }
  detach();
  memfd = held;
  data = static_cast<unsigned char*>(memory);
  mapped = size;
  length = size;
  dmabuf_fd = fd;
  return 0;
}

FakeDevice::FakeDevice(int fd, FakeConfig config)
    : fd_(fd),
      config_(std::move(config)),
      plug_(plug_state(config_.device)),
      fourcc_(config_.formats.front()) {
  std::lock_guard lock(plug_.mutex);
  generation_ = plug_.generation;
  plug_.priorities[this] = V4L2_PRIORITY_DEFAULT;
  if (plug_.fourcc == 0) plug_.fourcc = fourcc_;
}

void FakeDevice::load_format() {
  std::lock_guard lock(plug_.mutex);
  if (fourcc_ != plug_.fourcc || width_ != plug_.width || height_ != plug_.height)
    payloads_.clear();  // frames encoded for another format
  fourcc_ = plug_.fourcc;
  width_ = plug_.width;
  height_ = plug_.height;
  fps_ = plug_.fps;
}

void FakeDevice::store_format() {
  std::lock_guard lock(plug_.mutex);
  plug_.fourcc = fourcc_;
  plug_.width = width_;
  plug_.height = height_;
  plug_.fps = fps_;
}

FakeDevice::~FakeDevice() {
  std::unique_lock lock(mutex_);
  streamoff_locked();
  buffers_.clear();
  std::lock_guard plug_lock(plug_.mutex);
  plug_.priorities.erase(this);
  if (plug_.queue_owner == this) plug_.queue_owner = nullptr;
  if (plug_.priorities.empty()) {
    // The last close: the next open starts from the defaults, so one test's S_FMT is not the
    // next one's surprise (uvcvideo would keep it while the camera stays plugged).
    plug_.fourcc = 0;
    plug_.width = 640;
    plug_.height = 480;
    plug_.fps = 30;
  }
}

bool FakeDevice::gone_locked() const {
  std::lock_guard lock(plug_.mutex);
  return plug_.generation != generation_;
}

short FakeDevice::error_events() {
  std::lock_guard lock(mutex_);
  if (gone_locked()) return POLLERR | POLLHUP;
  if (!streaming_) return POLLERR;
  return 0;
}

void FakeDevice::wake_pollers() {
  // A dead device stays readable so that poll/select return at once and DQBUF says ENODEV.
  if (woke_dead_) return;
  woke_dead_ = true;
  const std::uint64_t lots = std::uint64_t{1} << 40;
  [[maybe_unused]] const ssize_t n = write(fd_, &lots, sizeof lots);
  changed_.notify_all();
}

int FakeDevice::priority_check() const {
  std::lock_guard lock(plug_.mutex);
  const v4l2_priority mine = plug_.priorities.at(this);
  for (const auto& [open, value] : plug_.priorities)
    if (value > mine) return -EBUSY;
  return 0;
}

int FakeDevice::queue_check() const {
  std::lock_guard lock(plug_.mutex);
  return plug_.queue_owner != nullptr && plug_.queue_owner != this ? -EBUSY : 0;
}

int FakeDevice::priority(unsigned long request, v4l2_priority& value) {
  std::lock_guard lock(plug_.mutex);
  if (request == VIDIOC_G_PRIORITY) {
    value = V4L2_PRIORITY_UNSET;
    for (const auto& [open, p] : plug_.priorities) value = std::max(value, p);
    return 0;
  }
  if (value < V4L2_PRIORITY_BACKGROUND || value > V4L2_PRIORITY_RECORD) return -EINVAL;
  const v4l2_priority mine = plug_.priorities.at(this);
  for (const auto& [open, p] : plug_.priorities)
    if (p > mine) return -EBUSY;
  plug_.priorities[this] = value;
  return 0;
}

int FakeDevice::scripted_failure(unsigned long request, const void* arg) {
  const auto& script = config_.fail_once;
  if (std::find(script.begin(), script.end(), request) == script.end()) return 0;
  // REQBUFS(0) frees: a driver fails allocating, and the teardown after the failure must work.
  if (request == VIDIOC_REQBUFS && static_cast<const v4l2_requestbuffers*>(arg)->count == 0) {
    return 0;
  }
  std::lock_guard lock(plug_.mutex);
  auto& failed = plug_.failed_once;
  if (std::find(failed.begin(), failed.end(), request) != failed.end()) return 0;
  failed.push_back(request);
  return request == VIDIOC_REQBUFS ? -ENOMEM : -EIO;
}

int FakeDevice::ioctl(unsigned long request, void* arg) {
  std::unique_lock lock(mutex_);
  if (gone_locked()) return -ENODEV;
  if (const int rc = scripted_failure(request, arg); rc != 0) return rc;
  load_format();
  switch (request) {
    case VIDIOC_S_FMT:
    case VIDIOC_S_PARM:
    case VIDIOC_S_INPUT:
    case VIDIOC_REQBUFS:
    case VIDIOC_STREAMON:
    case VIDIOC_STREAMOFF:
      if (const int rc = priority_check(); rc != 0) return rc;
      break;
    default:
      break;
  }
  switch (request) {
    case VIDIOC_REQBUFS:
    case VIDIOC_QBUF:
    case VIDIOC_DQBUF:
    case VIDIOC_EXPBUF:
    case VIDIOC_STREAMON:
    case VIDIOC_STREAMOFF:
      if (const int rc = queue_check(); rc != 0) return rc;
      break;
    default:
      break;
  }
  switch (request) {
    case VIDIOC_G_PRIORITY:
    case VIDIOC_S_PRIORITY:
      return priority(request, *static_cast<v4l2_priority*>(arg));
    case VIDIOC_QUERYCAP:
      return querycap(*static_cast<v4l2_capability*>(arg));
    case VIDIOC_ENUM_FMT:
      return enum_fmt(*static_cast<v4l2_fmtdesc*>(arg));
    case VIDIOC_ENUM_FRAMESIZES:
      return enum_framesizes(*static_cast<v4l2_frmsizeenum*>(arg));
    case VIDIOC_ENUM_FRAMEINTERVALS:
      return enum_frameintervals(*static_cast<v4l2_frmivalenum*>(arg));
    case VIDIOC_G_FMT:
      return g_fmt(*static_cast<v4l2_format*>(arg));
    case VIDIOC_TRY_FMT:
      return try_fmt(*static_cast<v4l2_format*>(arg));
    case VIDIOC_S_FMT:
      return s_fmt(*static_cast<v4l2_format*>(arg));
    case VIDIOC_G_PARM:
      return parm(*static_cast<v4l2_streamparm*>(arg), false);
    case VIDIOC_S_PARM:
      return parm(*static_cast<v4l2_streamparm*>(arg), true);
    case VIDIOC_REQBUFS:
      return reqbufs(*static_cast<v4l2_requestbuffers*>(arg));
    case VIDIOC_QUERYBUF:
      return querybuf(*static_cast<v4l2_buffer*>(arg));
    case VIDIOC_QBUF:
      return qbuf(*static_cast<v4l2_buffer*>(arg));
    case VIDIOC_EXPBUF:
      return expbuf(*static_cast<v4l2_exportbuffer*>(arg));
    case VIDIOC_DQBUF:
      return dqbuf(*static_cast<v4l2_buffer*>(arg), lock);
    case VIDIOC_STREAMON:
      return streamon(*static_cast<int*>(arg));
    case VIDIOC_STREAMOFF:
      if (*static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      streamoff_locked();
      return 0;
    case VIDIOC_ENUMINPUT: {
      auto& input = *static_cast<v4l2_input*>(arg);
      if (input.index != 0) return -EINVAL;
      const std::uint32_t index = input.index;
      std::memset(&input, 0, sizeof input);
      input.index = index;
      copy_name(input.name, sizeof input.name, "Camera 1");
      input.type = V4L2_INPUT_TYPE_CAMERA;
      return 0;
    }
    case VIDIOC_G_INPUT:
      *static_cast<int*>(arg) = 0;
      return 0;
    case VIDIOC_S_INPUT:
      return *static_cast<int*>(arg) == 0 ? 0 : -EINVAL;
    case VIDIOC_QUERYCTRL:
    case VIDIOC_QUERY_EXT_CTRL:
      return -EINVAL;  // a camera without controls
    default:
      return -ENOTTY;
  }
}

int FakeDevice::querycap(v4l2_capability& cap) {
  std::memset(&cap, 0, sizeof cap);
  copy_name(cap.driver, sizeof cap.driver, "fakev4l2");
  copy_name(cap.card, sizeof cap.card, "Fake UVC Camera");
  copy_name(cap.bus_info, sizeof cap.bus_info, "usb-fakev4l2-1");
  cap.version = (6u << 16) | (1u << 8);
  cap.device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_EXT_PIX_FORMAT;
  cap.capabilities = cap.device_caps | V4L2_CAP_DEVICE_CAPS;
  return 0;
}

int FakeDevice::enum_fmt(v4l2_fmtdesc& desc) {
  if (desc.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || desc.index >= config_.formats.size()) {
    return -EINVAL;
  }
  const std::uint32_t index = desc.index;
  std::memset(&desc, 0, sizeof desc);
  desc.index = index;
  desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  desc.pixelformat = config_.formats[index];
  desc.flags = desc.pixelformat == V4L2_PIX_FMT_MJPEG ? V4L2_FMT_FLAG_COMPRESSED : 0;
  copy_name(desc.description, sizeof desc.description, describe_format(desc.pixelformat));
  return 0;
}

int FakeDevice::enum_framesizes(v4l2_frmsizeenum& size) {
  const bool known = std::find(config_.formats.begin(), config_.formats.end(), size.pixel_format) !=
                     config_.formats.end();
  if (!known || size.index >= std::size(kSizes)) return -EINVAL;
  std::memset(size.reserved, 0, sizeof size.reserved);
  size.type = V4L2_FRMSIZE_TYPE_DISCRETE;
  size.discrete.width = static_cast<std::uint32_t>(kSizes[size.index].width);
  size.discrete.height = static_cast<std::uint32_t>(kSizes[size.index].height);
  return 0;
}

int FakeDevice::enum_frameintervals(v4l2_frmivalenum& interval) {
  const bool known = std::find(config_.formats.begin(), config_.formats.end(),
                               interval.pixel_format) != config_.formats.end();
  const bool size_ok = std::any_of(std::begin(kSizes), std::end(kSizes), [&](const Size& s) {
    return static_cast<std::uint32_t>(s.width) == interval.width &&
           static_cast<std::uint32_t>(s.height) == interval.height;
  });
  if (!known || !size_ok || interval.index >= std::size(kRates)) return -EINVAL;
  std::memset(interval.reserved, 0, sizeof interval.reserved);
  interval.type = V4L2_FRMIVAL_TYPE_DISCRETE;
  interval.discrete.numerator = 1;
  interval.discrete.denominator = static_cast<std::uint32_t>(kRates[interval.index]);
  return 0;
}

int FakeDevice::try_fmt(v4l2_format& format) const {
  if (format.type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
  v4l2_pix_format& pix = format.fmt.pix;
  if (std::find(config_.formats.begin(), config_.formats.end(), pix.pixelformat) ==
      config_.formats.end()) {
    pix.pixelformat = config_.formats.front();  // drivers substitute, they do not refuse
  }
  // The nearest advertised size, as uvcvideo picks the closest frame descriptor.
  const auto distance = [&](const Size& s) {
    return std::abs(s.width - static_cast<int>(pix.width)) +
           std::abs(s.height - static_cast<int>(pix.height));
  };
  const Size best =
      *std::min_element(std::begin(kSizes), std::end(kSizes),
                        [&](const Size& a, const Size& b) { return distance(a) < distance(b); });
  const std::uint32_t fourcc = pix.pixelformat;
  std::memset(&pix, 0, sizeof pix);
  pix.pixelformat = fourcc;
  pix.width = static_cast<std::uint32_t>(best.width);
  pix.height = static_cast<std::uint32_t>(best.height);
  pix.field = V4L2_FIELD_NONE;
  pix.bytesperline = bytes_per_line(fourcc, best.width);
  pix.sizeimage = size_image(fourcc, best.width, best.height);
  pix.colorspace = fourcc == V4L2_PIX_FMT_MJPEG ? V4L2_COLORSPACE_JPEG : V4L2_COLORSPACE_SRGB;
  return 0;
}

int FakeDevice::g_fmt(v4l2_format& format) const {
  if (format.type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
  format.fmt.pix.pixelformat = fourcc_;
  format.fmt.pix.width = static_cast<std::uint32_t>(width_);
  format.fmt.pix.height = static_cast<std::uint32_t>(height_);
  return try_fmt(format);
}

int FakeDevice::s_fmt(v4l2_format& format) {
  if (const int rc = try_fmt(format); rc != 0) return rc;
  if (!buffers_.empty()) return -EBUSY;  // vb2: the format is fixed while buffers exist
  {
    std::lock_guard lock(plug_.mutex);
    if (plug_.queue_owner != nullptr) return -EBUSY;  // another open's buffers
  }
  fourcc_ = format.fmt.pix.pixelformat;
  width_ = static_cast<int>(format.fmt.pix.width);
  height_ = static_cast<int>(format.fmt.pix.height);
  payloads_.clear();
  store_format();
  return 0;
}

int FakeDevice::parm(v4l2_streamparm& parm, bool set) {
  if (parm.type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
  v4l2_captureparm& capture = parm.parm.capture;
  if (set && queue_check() != 0) return -EBUSY;  // another open is streaming at its rate
  if (set && capture.timeperframe.numerator != 0 && capture.timeperframe.denominator != 0) {
    const double wanted =
        static_cast<double>(capture.timeperframe.denominator) / capture.timeperframe.numerator;
    fps_ = *std::min_element(std::begin(kRates), std::end(kRates), [&](int a, int b) {
      return std::abs(a - wanted) < std::abs(b - wanted);
    });
    store_format();
  }
  std::memset(&capture, 0, sizeof capture);
  capture.capability = V4L2_CAP_TIMEPERFRAME;
  capture.timeperframe.numerator = 1;
  capture.timeperframe.denominator = static_cast<std::uint32_t>(fps_);
  capture.readbuffers = 0;
  return 0;
}

int FakeDevice::reqbufs(v4l2_requestbuffers& request) {
  if (request.type != V4L2_BUF_TYPE_VIDEO_CAPTURE ||
      (request.memory != V4L2_MEMORY_MMAP && request.memory != V4L2_MEMORY_DMABUF)) {
    return -EINVAL;
  }
  request.capabilities = V4L2_BUF_CAP_SUPPORTS_MMAP | V4L2_BUF_CAP_SUPPORTS_DMABUF;
  // No cache hints (V4L2_BUF_CAP_SUPPORTS_MMAP_CACHE_HINTS): vb2 clears the memory flags asked.
  request.flags = 0;
  std::memset(request.reserved, 0, sizeof request.reserved);
  for (const auto& buffer : buffers_) {
    if (buffer->user_mappings > 0) return -EBUSY;  // vb2 refuses to free mapped buffers
  }
  streamoff_locked();
  buffers_.clear();
  const std::uint32_t count = std::min<std::uint32_t>(request.count, 32);
  const std::size_t length = size_image(fourcc_, width_, height_);
  memory_ = static_cast<v4l2_memory>(request.memory);
  for (std::uint32_t i = 0; i < count; ++i) {
    if (memory_ == V4L2_MEMORY_DMABUF) {
      buffers_.push_back(std::make_unique<FakeBuffer>());
      buffers_.back()->length = length;
    } else {
      buffers_.push_back(std::make_unique<FakeBuffer>(
          length, static_cast<std::uint32_t>(i * page_rounded(length))));
    }
  }
  request.count = count;
  std::lock_guard lock(plug_.mutex);
  plug_.queue_owner = count > 0 ? this : nullptr;
  return 0;
}

void FakeDevice::describe(const FakeBuffer& buffer, std::uint32_t index, v4l2_buffer& out) const {
  std::memset(&out, 0, sizeof out);
  out.index = index;
  out.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  out.memory = memory_;
  if (memory_ == V4L2_MEMORY_DMABUF) {
    out.m.fd = buffer.dmabuf_fd;
  } else {
    out.m.offset = buffer.offset;
  }
  out.length = static_cast<std::uint32_t>(buffer.length);
  out.bytesused = buffer.bytesused;
  out.sequence = buffer.sequence;
  out.timestamp = buffer.timestamp;
  out.field = V4L2_FIELD_NONE;
  out.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
  if (buffer.queued) out.flags |= V4L2_BUF_FLAG_QUEUED;
  if (buffer.done) out.flags |= V4L2_BUF_FLAG_DONE;
  if (buffer.user_mappings > 0) out.flags |= V4L2_BUF_FLAG_MAPPED;
  if (buffer.error) out.flags |= V4L2_BUF_FLAG_ERROR;
}

int FakeDevice::querybuf(v4l2_buffer& buffer) {
  if (buffer.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer.index >= buffers_.size()) {
    return -EINVAL;
  }
  describe(*buffers_[buffer.index], buffer.index, buffer);
  return 0;
}

int FakeDevice::qbuf(v4l2_buffer& buffer) {
  if (buffer.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer.memory != memory_ ||
      buffer.index >= buffers_.size()) {
    return -EINVAL;
  }
  FakeBuffer& target = *buffers_[buffer.index];
  if (target.queued || target.done) return -EINVAL;
  if (memory_ == V4L2_MEMORY_DMABUF) {
    if (const int rc = target.attach(buffer.m.fd, size_image(fourcc_, width_, height_)); rc != 0)
      return rc;
  }
  target.queued = true;
  queued_.push_back(buffer.index);
  describe(target, buffer.index, buffer);
  return 0;
}

// vb2_core_expbuf: MMAP buffers only; the dma-buf outlives the buffer (REQBUFS(0) while
// exported is fine), as libcamera's exportBuffers relies on.
int FakeDevice::expbuf(v4l2_exportbuffer& request) {
  if (request.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || memory_ != V4L2_MEMORY_MMAP ||
      request.index >= buffers_.size() || request.plane != 0 ||
      (request.flags & ~(O_CLOEXEC | O_ACCMODE)) != 0) {
    return -EINVAL;
  }
  const int fd = fcntl(buffers_[request.index]->memfd,
                       (request.flags & O_CLOEXEC) ? F_DUPFD_CLOEXEC : F_DUPFD, 0);
  if (fd < 0) return -errno;
  request.fd = fd;
  std::memset(request.reserved, 0, sizeof request.reserved);
  return 0;
}

int FakeDevice::dqbuf(v4l2_buffer& buffer, std::unique_lock<std::mutex>& lock) {
  if (buffer.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffer.memory != memory_) {
    return -EINVAL;
  }
  const bool blocking = (fcntl(fd_, F_GETFL) & O_NONBLOCK) == 0;
  while (blocking && done_.empty() && streaming_ && !gone_locked()) changed_.wait(lock);
  if (gone_locked()) return -ENODEV;
  if (!streaming_) return -EINVAL;
  if (done_.empty()) return -EAGAIN;
  const std::uint32_t index = done_.front();
  done_.pop_front();
  pollfd ready{fd_, POLLIN, 0};
  if (real::poll(&ready, 1, 0) == 1) {
    std::uint64_t one = 0;
    [[maybe_unused]] const ssize_t n = real::read(fd_, &one, sizeof one);  // EFD_SEMAPHORE: -1
  }
  FakeBuffer& source = *buffers_[index];
  source.done = false;
  describe(source, index, buffer);

  std::lock_guard plug_lock(plug_.mutex);
  ++plug_.frames_this_plug;
  if (config_.unplug_after && plug_.frames_this_plug >= *config_.unplug_after) {
    // The cable is pulled right after the N-th frame reached the application.
    plug_.unplugged = true;
    plug_.unplugged_at = std::chrono::steady_clock::now();
    ++plug_.generation;
    wake_pollers();
  }
  return 0;
}

int FakeDevice::streamon(const int& type) {
  if (type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buffers_.empty()) return -EINVAL;
  if (streaming_) return 0;
  if (payloads_.empty()) {
    payloads_ = encode_frames(config_.frames_dir, fourcc_, width_, height_, config_.keep_dht);
  }
  streaming_ = true;
  stop_ = false;
  sequence_ = 0;
  producer_ = std::thread([this] { produce(); });
  return 0;
}

void FakeDevice::streamoff_locked() {
  if (producer_.joinable()) {
    stop_ = true;
    changed_.notify_all();
    std::thread producer = std::move(producer_);
    mutex_.unlock();
    producer.join();
    mutex_.lock();
  }
  streaming_ = false;
  // STREAMOFF returns every buffer to the application, queued or done.
  for (auto& buffer : buffers_) buffer->queued = buffer->done = false;
  queued_.clear();
  done_.clear();
  changed_.notify_all();  // a blocking DQBUF on another thread returns now (EINVAL)
  if (!gone_locked()) {
    pollfd ready{fd_, POLLIN, 0};
    std::uint64_t one = 0;
    while (real::poll(&ready, 1, 0) == 1 && real::read(fd_, &one, sizeof one) > 0) {
    }
  }
}

void FakeDevice::produce() {
  std::unique_lock lock(mutex_);
  auto next = std::chrono::steady_clock::now();
  // A camera settling its exposure sends its first frame late.
  if (config_.first_frame_ms) next += std::chrono::milliseconds(*config_.first_frame_ms);
  while (!stop_) {
    next += std::chrono::microseconds(1'000'000 / fps_);
    changed_.wait_until(lock, next, [&] { return stop_; });
    if (stop_) break;
    if (gone_locked()) {
      wake_pollers();
      continue;
    }
    if (config_.stall_after && produced_this_open_ >= *config_.stall_after) continue;
    if (queued_.empty()) {
      ++sequence_;  // the application is late: the sensor's frame is lost
      continue;
    }
    const std::uint32_t index = queued_.front();
    queued_.pop_front();
    FakeBuffer& buffer = *buffers_[index];
    fill(buffer);
    buffer.queued = false;
    buffer.done = true;
    done_.push_back(index);
    ++produced_this_open_;
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = write(fd_, &one, sizeof one);
    changed_.notify_all();
  }
}

void FakeDevice::fill(FakeBuffer& buffer) {
  const Payload& payload = payloads_[sequence_ % payloads_.size()];
  const std::size_t size = std::min(payload.size(), buffer.length);
  std::memcpy(buffer.data, payload.data(), size);
  buffer.bytesused = static_cast<std::uint32_t>(size);
  const bool odd = (sequence_ % 2) == 1;
  if (config_.short_frames && odd) buffer.bytesused /= 2;
  if (config_.corrupt_mjpeg && odd && fourcc_ == V4L2_PIX_FMT_MJPEG) {
    if (sequence_ % 4 == 1) {
      buffer.data[0] = 0;  // lost start: no SOI
    } else {
      buffer.bytesused = static_cast<std::uint32_t>(size * 3 / 5);  // lost end: no EOI
    }
  }
  buffer.error = config_.error_after && produced_this_open_ >= *config_.error_after;
  buffer.sequence = sequence_++;
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  buffer.timestamp.tv_sec = now.tv_sec;
  buffer.timestamp.tv_usec = now.tv_nsec / 1000;
}

void* FakeDevice::map_buffer(void* addr, std::size_t length, int prot, int flags, off_t offset) {
  std::lock_guard lock(mutex_);
  if (gone_locked()) {
    errno = ENODEV;
    return nullptr;
  }
  for (auto& buffer : buffers_) {
    if (memory_ == V4L2_MEMORY_MMAP && buffer->offset == static_cast<std::uint32_t>(offset) &&
        length <= page_rounded(buffer->length)) {
      void* mapped = real::mmap(addr, length, prot, flags, buffer->memfd, 0);
      if (mapped == MAP_FAILED) return nullptr;
      ++buffer->user_mappings;
      return mapped;
    }
  }
  errno = EINVAL;
  return nullptr;
}

void FakeDevice::unmapped(std::uint32_t offset) {
  std::lock_guard lock(mutex_);
  for (auto& buffer : buffers_) {
    if (buffer->offset == offset && buffer->user_mappings > 0) --buffer->user_mappings;
  }
}

}  // namespace shadescan::fakev4l2
