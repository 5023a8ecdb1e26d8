#pragma once
// Record IDs and timestamps as the spool protocol writes them.

#include <chrono>
#include <string>

#include "capture/frame.hpp"

namespace shadescan {

// "20261213T033803_123456-<16 chars>": UTC capture time to the microsecond, so that IDs sort by
// capture time, then the frame's content key (the same input always gets the same ID) or, for
// live frames, the sequence number. No dots, so "<id>.<format>" splits unambiguously.
std::string frame_id(const Frame& frame);

// RFC 3339 in UTC with microseconds: "2026-12-13T03:38:03.123456Z".
std::string rfc3339(std::chrono::system_clock::time_point t);

}  // namespace shadescan
