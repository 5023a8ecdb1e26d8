#pragma once
// A one-frame mailbox between a capture thread and the daemon: the newest frame wins, so a slow
// consumer always gets the freshest picture and never a backlog.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <utility>

namespace shadescan {

template <typename T>
class LatestSlot {
 public:
  // True when an untaken older value was replaced (a dropped frame).
  bool put(T value) {
    bool replaced = false;
    {
      std::lock_guard lock(mutex_);
      replaced = value_.has_value();
      value_ = std::move(value);
    }
    ready_.notify_one();
    return replaced;
  }

  std::optional<T> take_until(std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    ready_.wait_until(lock, deadline, [&] { return value_.has_value() || closed_; });
    return std::exchange(value_, std::nullopt);
  }

  // Wakes every waiter for good (the source is going away).
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<T> value_;
  bool closed_ = false;
};

}  // namespace shadescan
