#include "capture/camera/frame_delivery.hpp"

#include <exception>

#include "capture/camera/frame_convert.hpp"

namespace shadescan {

std::optional<Frame> take_decoded_frame(LatestSlot<RawFrame>& slot,
                                        std::chrono::milliseconds timeout, std::uint64_t& delivered,
                                        const std::function<std::string()>& origin,
                                        std::mutex& mutex, SourceStatus& status) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  do {  // at least one look, so next(0ms) still returns a frame that is already there
    std::optional<RawFrame> raw = slot.take_until(deadline);
    if (!raw) return std::nullopt;
    try {
      Frame frame;
      frame.bgr = to_bgr(*raw);
      frame.captured_at = raw->captured_at;
      {
        std::lock_guard lock(mutex);  // status() reads it for the captured count
        frame.sequence = delivered++;
      }
      frame.origin = origin();
      return frame;
    } catch (const std::exception& e) {  // does not decode, or an OpenCV assertion
      std::lock_guard lock(mutex);
      ++status.dropped.damaged;
      status.last_error = e.what();
    }
  } while (std::chrono::steady_clock::now() < deadline);
  return std::nullopt;
}

}  // namespace shadescan
