#pragma once
// One open file of the fake camera: the V4L2 object model (format, rate, MMAP buffers, the
// queued/done lists, streaming) plus a producer thread that fills a queued buffer per frame
// interval, like a UVC camera's isochronous stream.

#include <linux/videodev2.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "fake_config.hpp"
#include "fake_frames.hpp"

namespace shadescan::fakev4l2 {

// The unplug/replug script is shared by every open of one device path, as a USB port would be;
// each path has its own, so tests in one process can use separate fake devices.
struct PlugState {
  std::mutex mutex;
  bool unplugged = false;
  std::chrono::steady_clock::time_point unplugged_at;
  std::uint64_t generation = 0;        // bumps at each unplug: older opens are dead files
  std::uint64_t frames_this_plug = 0;  // dequeued frames since the last (re)plug
  // What every open of one device shares, as a V4L2 driver's state is per device, not per file:
  // each open's priority (v4l2_prio_state: the highest one rules), and vb2's queue owner, the
  // open whose REQBUFS allocated the buffers (other opens get EBUSY for the queue's ioctls).
  std::map<const void*, v4l2_priority> priorities;
  const void* queue_owner = nullptr;
  // The format and rate, set by any open and seen by all (0: not set since the last close).
  std::uint32_t fourcc = 0;
  int width = 640;
  int height = 480;
  int fps = 30;
  // FAKEV4L2_FAIL_ONCE: the requests that have failed their once (for this device path).
  std::vector<unsigned long> failed_once;
};

PlugState& plug_state(const std::string& path);

// True when the path can be opened now (applies the replug delay).
bool device_present(const FakeConfig& config);

// A buffer's memory is a memfd, so the application's mmap is a real mapping of it and
// munmap/close order does not matter, as with vb2. VIDIOC_EXPBUF hands out a dup of the memfd
// as the buffer's dma-buf. A DMABUF buffer owns no memory: QBUF attaches the application's fd
// (a dup of it, as vb2 holds a reference on the dma-buf) and frames are written through it.
struct FakeBuffer {
  int memfd = -1;                 // MMAP: the memory; DMABUF: the attached dma-buf (or -1)
  unsigned char* data = nullptr;  // the driver's own mapping, to fill frames
  std::size_t mapped = 0;         // the size of that mapping
  std::size_t length = 0;
  std::uint32_t offset = 0;  // the mmap cookie reported by QUERYBUF
  int dmabuf_fd = -1;        // DMABUF: the application's fd at the last QBUF (QUERYBUF says it)
  bool queued = false;
  bool done = false;
  std::uint32_t bytesused = 0;
  bool error = false;  // V4L2_BUF_FLAG_ERROR: uvcvideo's mark of a frame whose transfer failed
  std::uint32_t sequence = 0;
  timeval timestamp{};
  int user_mappings = 0;

  FakeBuffer(std::size_t length, std::uint32_t offset);
  FakeBuffer() = default;  // a DMABUF slot
  ~FakeBuffer();
  // DMABUF: takes the application's fd for this slot (keeps the current one if it is the same
  // file). 0, or -EINVAL when it is not a mappable buffer of at least `needed` bytes.
  int attach(int fd, std::size_t needed);
  void detach();
  FakeBuffer(const FakeBuffer&) = delete;
  FakeBuffer& operator=(const FakeBuffer&) = delete;
};

class FakeDevice {
 public:
  FakeDevice(int fd, FakeConfig config);
  ~FakeDevice();
  FakeDevice(const FakeDevice&) = delete;
  FakeDevice& operator=(const FakeDevice&) = delete;

  // 0 or -errno.
  int ioctl(unsigned long request, void* arg);
  // The application's mapping of a buffer, or nullptr with errno set.
  void* map_buffer(void* addr, std::size_t length, int prot, int flags, off_t offset);
  void unmapped(std::uint32_t offset);
  // POLLERR|POLLHUP for an unplugged device or one that is not streaming, as vb2 reports.
  short error_events();

 private:
  bool gone_locked() const;
  // -EIO (-ENOMEM for REQBUFS) the first time FAKEV4L2_FAIL_ONCE names this request, else 0.
  int scripted_failure(unsigned long request, const void* arg);
  // 0, or -EBUSY when another open holds a higher priority (video_ioctl2's INFO_FL_PRIO check).
  int priority_check() const;
  // 0, or -EBUSY when another open owns the buffer queue (vb2_queue_is_busy).
  int queue_check() const;
  int priority(unsigned long request, v4l2_priority& value);
  // The device's format and rate into this open's copy (at each ioctl), and back (after S_FMT
  // and S_PARM).
  void load_format();
  void store_format();
  int querycap(v4l2_capability& cap);
  int enum_fmt(v4l2_fmtdesc& desc);
  int enum_framesizes(v4l2_frmsizeenum& size);
  int enum_frameintervals(v4l2_frmivalenum& interval);
  int try_fmt(v4l2_format& format) const;
  int s_fmt(v4l2_format& format);
  int g_fmt(v4l2_format& format) const;
  int parm(v4l2_streamparm& parm, bool set);
  int reqbufs(v4l2_requestbuffers& request);
  int querybuf(v4l2_buffer& buffer);
  int qbuf(v4l2_buffer& buffer);
  int expbuf(v4l2_exportbuffer& request);
  int dqbuf(v4l2_buffer& buffer, std::unique_lock<std::mutex>& lock);
  int streamon(const int& type);
  void streamoff_locked();
  void describe(const FakeBuffer& buffer, std::uint32_t index, v4l2_buffer& out) const;
  void produce();
  void fill(FakeBuffer& buffer);
  void wake_pollers();

  int fd_;
  FakeConfig config_;
  PlugState& plug_;
  std::uint64_t generation_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::uint32_t fourcc_;
  int width_ = 640;
  int height_ = 480;
  int fps_ = 30;
  std::vector<std::unique_ptr<FakeBuffer>> buffers_;
  v4l2_memory memory_ = V4L2_MEMORY_MMAP;  // of the buffers REQBUFS made
  std::deque<std::uint32_t> queued_;
  std::deque<std::uint32_t> done_;
  std::vector<Payload> payloads_;
  bool streaming_ = false;
  bool stop_ = false;
  bool woke_dead_ = false;      // pollers of a dead device are woken once, for good
  std::uint32_t sequence_ = 0;  // frames the sensor produced since STREAMON
  std::uint64_t produced_this_open_ = 0;
  std::thread producer_;
};

}  // namespace shadescan::fakev4l2
