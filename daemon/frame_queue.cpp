#include "frame_queue.hpp"

namespace shadescan {

bool FrameQueue::push(Frame frame) {
  std::unique_lock lock(mutex_);
  if (!newest_wins_) changed_.wait(lock, [&] { return closed_ || frames_.size() < capacity_; });
  if (closed_) return false;
  if (frames_.size() >= capacity_) {
    frames_.pop_front();
    ++dropped_;
  }
  frames_.push_back(std::move(frame));
  changed_.notify_all();
  return true;
}

std::optional<Frame> FrameQueue::pop(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return closed_ || !frames_.empty(); }))
    return std::nullopt;
  if (frames_.empty()) return std::nullopt;
  Frame frame = std::move(frames_.front());
  frames_.pop_front();
  changed_.notify_all();
  return frame;
}

std::deque<Frame> FrameQueue::close() {
  const std::lock_guard lock(mutex_);
  closed_ = true;
  changed_.notify_all();
  return std::move(frames_);
}

std::uint64_t FrameQueue::dropped() const {
  const std::lock_guard lock(mutex_);
  return dropped_;
}

std::size_t FrameQueue::size() const {
  const std::lock_guard lock(mutex_);
  return frames_.size();
}

}  // namespace shadescan
