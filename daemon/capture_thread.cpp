#include "capture_thread.hpp"

#include "pipeline/error.hpp"

namespace shadescan {
namespace {

// Two frames: one being handed over while the next arrives; more would only add latency.
constexpr std::size_t queue_capacity = 2;
// How long the source may block before the thread checks whether it should stop.
constexpr std::chrono::milliseconds poll_period{100};

}  // namespace

CaptureThread::CaptureThread(std::unique_ptr<Source> source)
    : source_(std::move(source)),
      queue_(queue_capacity, source_->live()),
      thread_([this] { run(); }) {}

CaptureThread::~CaptureThread() { stop(); }

void CaptureThread::run() {
  try {
    while (!stop_) {
      std::optional<Frame> frame = source_->next(poll_period);
      if (!frame) {
        if (source_->status().state == SourceState::finished) break;
        continue;
      }
      ++captured_;
      Frame copy_for_release;
      const bool file_backed = !source_->live();
      if (file_backed) copy_for_release = *frame;  // cheap: cv::Mat shares its pixels
      if (!queue_.push(std::move(*frame)) && file_backed)
        source_->acknowledge(copy_for_release, FrameOutcome::released);
    }
  } catch (const std::exception& e) {
    const std::lock_guard lock(error_mutex_);
    fatal_error_ = e.what();
  }
  ended_ = true;
}

void CaptureThread::stop() {
  stop_ = true;
  std::deque<Frame> left = queue_.close();
  if (thread_.joinable()) thread_.join();
  for (const Frame& frame : left) source_->acknowledge(frame, FrameOutcome::released);
}

std::string CaptureThread::fatal_error() const {
  const std::lock_guard lock(error_mutex_);
  return fatal_error_;
}

}  // namespace shadescan
