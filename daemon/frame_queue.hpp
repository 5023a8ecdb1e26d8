#pragma once
// The bounded queue between the capture thread and the pipeline. For a live source the newest
// frame wins (the oldest queued one is dropped); for a file-backed source the producer waits, so
// that no input is ever lost to flow control.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

#include "capture/frame.hpp"

namespace shadescan {

class FrameQueue {
 public:
  FrameQueue(std::size_t capacity, bool newest_wins)
      : capacity_(capacity), newest_wins_(newest_wins) {}

  // False when the queue was closed before the frame could be queued.
  bool push(Frame frame);
  std::optional<Frame> pop(std::chrono::milliseconds timeout);
  // Wakes every waiter; push fails from now on. Returns the frames still queued.
  std::deque<Frame> close();

  std::uint64_t dropped() const;
  std::size_t size() const;

 private:
  const std::size_t capacity_;
  const bool newest_wins_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Frame> frames_;
  std::uint64_t dropped_ = 0;
  bool closed_ = false;
};

}  // namespace shadescan
