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

// The module to load: `build_path` for a program run from the build tree (its executable lies
// under `build_dir`), else `name` in installed_module_dir beside the executable, never the
// other way round: a module of another build is an ABI mismatch. The environment variable
// `override_env`, when set, wins.
std::filesystem::path module_path(const char* override_env, std::string_view build_dir,
                                  const char* build_path, const char* name);

// dlopen (RTLD_NOW | RTLD_LOCAL, never unloaded), then dlsym. Throws Error(io) naming the module
// and saying what dlerror said.
void* module_symbol(const std::filesystem::path& module, const char* symbol);

}  // namespace shadescan
