#pragma once
// Writing a file so that readers see the old content or the new, never a part.

#include <filesystem>
#include <string_view>

namespace shadescan {

// Writes `data` to `path`, fsynced when `durable`. Throws Error(io) naming the path and the
// errno text (ENOSPC, EACCES, ...); a failed write removes what it had written.
void write_file(const std::filesystem::path& path, std::string_view data, bool durable);

// write_file into `staging`, then rename over `target` (same file system) and, when durable,
// fsync target's directory.
void replace_file(const std::filesystem::path& staging, const std::filesystem::path& target,
                  std::string_view data, bool durable);

}  // namespace shadescan
