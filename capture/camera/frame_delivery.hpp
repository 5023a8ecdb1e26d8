#pragma once
// The daemon's side of a live camera's one-slot mailbox, shared by the V4L2 and libcamera
// sources: take the newest raw frame and decode it to BGR.

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "capture/camera/raw_frame.hpp"
#include "capture/frame.hpp"
#include "capture/latest_slot.hpp"
#include "capture/source.hpp"

namespace shadescan {

// Waits at most `timeout` for a frame in `slot` and returns it decoded, numbered from
// `delivered` (which it advances) and named by `origin()`. A frame that does not decode is
// counted in `status` (dropped, last_error; under `mutex`) and the next one is waited for until
// the deadline. Looks at least once, so a zero timeout still returns a frame already there.
std::optional<Frame> take_decoded_frame(LatestSlot<RawFrame>& slot,
                                        std::chrono::milliseconds timeout, std::uint64_t& delivered,
                                        const std::function<std::string()>& origin,
                                        std::mutex& mutex, SourceStatus& status);

}  // namespace shadescan
