#pragma once
// Folders the sources and the daemon write into.

#include <filesystem>

namespace shadescan {

// Creates `dir` and any missing parents. Throws Error(io) when that fails or when `dir` exists
// and is not a directory.
void ensure_directory(const std::filesystem::path& dir);

}  // namespace shadescan
