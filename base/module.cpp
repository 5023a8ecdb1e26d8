#include "base/module.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <string>
#include <system_error>

#include "base/error.hpp"

namespace shadescan {

namespace fs = std::filesystem;

fs::path module_path(const char* override_env, std::string_view build_dir, const char* build_path,
                     const char* name) {
  if (const char* path = std::getenv(override_env); path && *path) return path;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const std::string text = exe.string();
  if (!ec && text.size() > build_dir.size() && text.starts_with(build_dir) &&
      text[build_dir.size()] == '/')
    return build_path;
  return (exe.parent_path() / installed_module_dir / name).lexically_normal();
}

void* module_symbol(const fs::path& module, const char* symbol) {
  void* handle = ::dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw Error(ErrorKind::io, std::string("cannot load a module: ") + ::dlerror());
  void* found = ::dlsym(handle, symbol);
  if (!found) throw Error(ErrorKind::io, "the module " + module.string() + " has no " + symbol);
  return found;
}

}  // namespace shadescan
