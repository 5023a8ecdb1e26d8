#pragma once
// Modules: shared objects of this project loaded with dlopen, so that a program pays for a
// heavy library (OpenCV's videoio with ffmpeg and GStreamer; the daemon itself, for its
// launcher) only when it needs it.

#include <filesystem>
#include <string_view>

namespace shadescan {

// Installed modules live in <prefix>/lib/shadescan/, found from the executable (<prefix>/bin or
// <prefix>/sbin), so an installation works wherever its prefix is.
inline constexpr const char* installed_module_dir = "../lib/shadescan";

// Where the module file `name` is: in `build_module_dir` for a program run from the build tree
// (its executable lies under `build_dir`), else in installed_module_dir beside the executable,
// never the other way round: a module of another build is an ABI mismatch. The environment
// variable SHADESCAN_MODULE_DIR, when set, names the folder instead.
std::filesystem::path module_path(std::string_view name, std::string_view build_dir,
                                  std::string_view build_module_dir);

// dlopen (RTLD_NOW | RTLD_LOCAL, never unloaded), then dlsym. Throws Error(io) naming the module
// and saying what dlerror said.
void* module_symbol(const std::filesystem::path& module, const char* symbol);

}  // namespace shadescan
