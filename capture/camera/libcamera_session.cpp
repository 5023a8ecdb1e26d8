#include "capture/camera/libcamera_session.hpp"

#include <linux/videodev2.h>

#include <libcamera/base/object.h>
#include <libcamera/formats.h>
#include <algorithm>
#include <cstring>

#include "base/error.hpp"

namespace shadescan {
namespace {

// An object on libcamera's thread that does nothing when called there (see drain()).
class Fence : public libcamera::Object {
 public:
  void pass() {}
};

struct Conversion {
  libcamera::PixelFormat format;
  std::uint32_t fourcc;
};

// Preferred first: formats that need no decoding. libcamera's RGB888 is B,G,R in memory
// (V4L2's BGR24) and its BGR888 is R,G,B (V4L2's RGB24).
const Conversion kConversions[] = {
    {libcamera::formats::YUYV, V4L2_PIX_FMT_YUYV},
    {libcamera::formats::NV12, V4L2_PIX_FMT_NV12},
    {libcamera::formats::RGB888, V4L2_PIX_FMT_BGR24},
    {libcamera::formats::BGR888, V4L2_PIX_FMT_RGB24},
    {libcamera::formats::MJPEG, V4L2_PIX_FMT_MJPEG},
};

}  // namespace

LibcameraSession::LibcameraSession(std::shared_ptr<libcamera::Camera> camera,
                                   const LibcameraOptions& options, FrameSink on_frame,
                                   std::function<void()> on_lost)
    : camera_(std::move(camera)), on_frame_(std::move(on_frame)), on_lost_(std::move(on_lost)) {
  try {
    open(options);
  } catch (...) {
    // Left acquired, the camera would refuse every later attempt (EBUSY) until the manager
    // ends, and its signals would call into this freed object.
    close();
    throw;
  }
}

void LibcameraSession::open(const LibcameraOptions& options) {
  const auto fail = [&](const std::string& step, int rc) {
    throw Error(ErrorKind::device,
                "camera " + camera_->id() + ": " + step + ": " + std::strerror(rc < 0 ? -rc : rc));
  };
  if (const int rc = camera_->acquire(); rc != 0) fail("acquire", rc);
  acquired_ = true;
  camera_->disconnected.connect(this, [this] {
    disconnected_ = true;
    if (on_lost_) on_lost_();
  });
  configure(options);

  allocator_ = std::make_unique<libcamera::FrameBufferAllocator>(camera_);
  if (const int rc = allocator_->allocate(stream_); rc < 0) fail("allocate buffers", rc);
  for (const auto& buffer : allocator_->buffers(stream_)) {
    std::unique_ptr<libcamera::Request> request = camera_->createRequest();
    if (!request) fail("create request", ENOMEM);
    if (const int rc = request->addBuffer(stream_, buffer.get()); rc != 0) fail("add buffer", rc);
    requests_.push_back(std::move(request));
  }
  map_planes();
  // One request stays out of the stream for the destructor's probe (uvcvideo allocates 4).
  if (requests_.size() >= 2) probe_ = requests_.back().get();

  camera_->requestCompleted.connect(this, &LibcameraSession::on_request_completed);
  camera_->bufferCompleted.connect(this, &LibcameraSession::on_buffer_completed);
  last_frame_ = std::chrono::steady_clock::now().time_since_epoch().count();
  if (const int rc = camera_->start(); rc != 0) fail("start", rc);
  started_ = true;
  for (auto& request : requests_) {
    if (request.get() == probe_) continue;
    if (const int rc = camera_->queueRequest(request.get()); rc != 0) fail("queue request", rc);
  }
}

LibcameraSession::~LibcameraSession() { close(); }

void LibcameraSession::drain() noexcept {
  // Messages to one thread are handled in order: a blocking call of an object living there
  // returns after everything posted before it. Twice: a completion handler already running when
  // closing_ was set may still post a requeue, behind the first call.
  auto* fence = new Fence;
  fence->moveToThread(camera_->thread());
  for (int round = 0; round < 2; ++round) {
    fence->invokeMethod(&Fence::pass, libcamera::ConnectionTypeBlocking);
  }
  fence->deleteLater();  // an Object is destroyed in its own thread (or at its manager's end)
}

void LibcameraSession::close() noexcept {
  closing_ = true;
  bool stopped = !started_;
  if (started_) {
    // The probe: QBUF of the spare request. Then libcamera's requeues of completed requests
    // (none after closing_) and the probe are handled before anything is decided or freed.
    if (probe_ != nullptr && !disconnected_) camera_->queueRequest(probe_.load());
    drain();
    // stop() on a camera libcamera knows is disconnected does nothing (ENODEV); on a dead
    // device it does not know of, it aborts. Either way the camera stays running.
    if (!disconnected_ && !probe_cancelled_) {
      stopped = camera_->stop() == 0;  // completes every pending request as cancelled
    }
  }
  started_ = false;
  camera_->requestCompleted.disconnect(this);
  camera_->bufferCompleted.disconnect(this);
  camera_->disconnected.disconnect(this);
  probe_ = nullptr;
  requests_.clear();
  mappings_.clear();
  if (allocator_ && stream_ != nullptr) allocator_->free(stream_);
  allocator_.reset();
  // A running camera cannot be released (EBUSY); its manager's end destroys it.
  if (acquired_ && stopped) camera_->release();
  acquired_ = false;
}

void LibcameraSession::configure(const LibcameraOptions& options) {
  config_ = camera_->generateConfiguration({libcamera::StreamRole::Viewfinder});
  if (!config_ || config_->empty()) {
    throw Error(ErrorKind::device, "camera " + camera_->id() + " has no viewfinder stream");
  }
  libcamera::StreamConfiguration& stream = config_->at(0);
  const std::vector<libcamera::PixelFormat> offered = stream.formats().pixelformats();
  const Conversion* chosen = nullptr;
  for (const Conversion& c : kConversions) {
    if (std::find(offered.begin(), offered.end(), c.format) != offered.end()) {
      chosen = &c;
      break;
    }
  }
  if (chosen == nullptr) {
    throw Error(ErrorKind::device,
                "camera " + camera_->id() + " offers no pixel format shadescan can convert");
  }
  stream.pixelFormat = chosen->format;
  stream.size =
      libcamera::Size(static_cast<unsigned>(options.width), static_cast<unsigned>(options.height));
  // Adjusted (the camera picks the nearest size) is fine; only Invalid is not.
  if (config_->validate() == libcamera::CameraConfiguration::Invalid) {
    throw Error(ErrorKind::device, "camera " + camera_->id() + " refused the configuration");
  }
  if (stream.pixelFormat != chosen->format) {
    throw Error(ErrorKind::device, "camera " + camera_->id() + " replaced pixel format " +
                                       chosen->format.toString() + " by " +
                                       stream.pixelFormat.toString());
  }
  if (const int rc = camera_->configure(config_.get()); rc != 0) {
    throw Error(ErrorKind::device,
                "camera " + camera_->id() + ": configure: " + std::strerror(-rc));
  }
  stream_ = stream.stream();
  fourcc_ = chosen->fourcc;
  width_ = static_cast<int>(stream.size.width);
  height_ = static_cast<int>(stream.size.height);
  stride_ = static_cast<int>(stream.stride);
}

void LibcameraSession::map_planes() {
  // Planes of one buffer often share a dmabuf at different offsets: map each fd once, whole.
  std::map<int, std::size_t> extent;
  for (const auto& buffer : allocator_->buffers(stream_)) {
    for (const libcamera::FrameBuffer::Plane& plane : buffer->planes()) {
      const int fd = plane.fd.get();
      extent[fd] = std::max<std::size_t>(extent[fd], std::size_t{plane.offset} + plane.length);
    }
  }
  for (const auto& [fd, length] : extent) {
    MappedBuffer mapped(fd, length, 0, PROT_READ);
    if (!mapped.valid()) {
      throw Error(ErrorKind::device, "camera " + camera_->id() + ": mmap: " + std::strerror(errno));
    }
    mappings_.emplace(fd, std::move(mapped));
  }
}

void LibcameraSession::on_buffer_completed(libcamera::Request* request,
                                           libcamera::FrameBuffer* buffer) {
  if (buffer->metadata().status != libcamera::FrameMetadata::FrameCancelled) return;
  if (request == probe_) {
    probe_cancelled_ = true;
  } else if (!closing_) {
    if (!buffer_refused_.exchange(true) && on_lost_) on_lost_();
  }
}

void LibcameraSession::on_request_completed(libcamera::Request* request) {
  if (request->status() == libcamera::Request::RequestCancelled) return;
  const libcamera::FrameBuffer* buffer = request->buffers().begin()->second;
  const libcamera::FrameMetadata& metadata = buffer->metadata();
  if (metadata.status == libcamera::FrameMetadata::FrameSuccess) {
    RawFrame frame;
    frame.fourcc = fourcc_;
    frame.width = width_;
    frame.height = height_;
    frame.bytes_per_line = fourcc_ == V4L2_PIX_FMT_MJPEG ? 0 : stride_;
    frame.captured_at = std::chrono::system_clock::now();
    // Planes are concatenated (NV12: Y rows then UV rows at the same stride).
    const auto& planes = buffer->planes();
    for (std::size_t i = 0; i < planes.size(); ++i) {
      const MappedBuffer& mapped = mappings_.at(planes[i].fd.get());
      const std::size_t used =
          i < metadata.planes().size() ? metadata.planes()[i].bytesused : planes[i].length;
      const auto bytes =
          mapped.bytes(mapped.length())
              .subspan(planes[i].offset, std::min<std::size_t>(used, planes[i].length));
      frame.bytes.insert(frame.bytes.end(), bytes.begin(), bytes.end());
    }
    last_frame_ = std::chrono::steady_clock::now().time_since_epoch().count();
    delivered_ = true;
    failed_in_a_row_ = 0;
    on_frame_(std::move(frame));
  } else {
    ++failed_in_a_row_;
  }
  if (closing_) return;  // the teardown frees the requests
  request->reuse(libcamera::Request::ReuseBuffers);
  camera_->queueRequest(request);
}

}  // namespace shadescan
