#pragma once
// The watch folder: every file that appears in the inbox becomes one frame. Inputs are claimed by
// renaming them into <spool>/processing/ (the Maildir way: nobody else sees them half-handled),
// and retired on acknowledge: deleted or moved to done/ once published, moved to failed/ if not.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string_view>

#include "capture/source.hpp"

namespace shadescan {

struct WatchOptions {
  std::filesystem::path inbox;
  std::filesystem::path processing;  // <spool>/processing: same file system as the inbox
  std::filesystem::path done;        // <spool>/done, where after = "keep" moves published inputs
  std::filesystem::path failed;      // <spool>/failed, the quarantine
  std::filesystem::path attempts_dir = {};  // empty: <spool>/attempts (capture/attempt_log.hpp)
  bool keep = false;                        // after = "keep"
  int attempts = 5;  // runs that may die while processing an input before it is quarantined
  std::int64_t max_pixels = 50'000'000;
};

// Writers write elsewhere or under such a name and rename when done.
bool is_ignored_input_name(std::string_view name);

// Creates the folders that are missing; throws Error(io) naming the path that cannot be created
// and Error(config) when the inbox is not on the spool's file system (a claim must be a rename).
std::unique_ptr<Source> make_watch_source(const WatchOptions& options);

}  // namespace shadescan
