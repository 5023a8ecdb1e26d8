#pragma once
// The source runs on its own thread, so that a camera keeps being drained while the pipeline
// works; frames reach the pipeline through the FrameQueue.

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "capture/source.hpp"
#include "frame_queue.hpp"

namespace shadescan {

class CaptureThread {
 public:
  explicit CaptureThread(std::unique_ptr<Source> source);
  ~CaptureThread();  // stop()
  CaptureThread(const CaptureThread&) = delete;
  CaptureThread& operator=(const CaptureThread&) = delete;

  std::optional<Frame> pop(std::chrono::milliseconds timeout) { return queue_.pop(timeout); }
  // Stops the source and joins; frames still queued are acknowledged as released.
  void stop();

  // The source finished (a replay ended) or failed, and every frame has been taken.
  bool drained() const { return ended_ && queue_.size() == 0; }
  // Non-empty when the source threw: the daemon cannot go on with it.
  std::string fatal_error() const;

  Source& source() { return *source_; }
  const Source& source() const { return *source_; }
  std::uint64_t captured() const { return captured_; }
  std::uint64_t dropped() const { return queue_.dropped(); }

 private:
  void run();

  std::unique_ptr<Source> source_;
  FrameQueue queue_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> ended_{false};
  std::atomic<std::uint64_t> captured_{0};
  mutable std::mutex error_mutex_;
  std::string fatal_error_;
  std::thread thread_;  // last: starts after everything it uses exists
};

}  // namespace shadescan
