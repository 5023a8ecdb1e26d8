#include "base/module.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <string>
#include <system_error>

#include "base/error.hpp"

namespace shadescan {

namespace fs = std::filesystem;

fs::path module_path(std::string_view name, std::string_view build_dir,
                     std::string_view build_module_dir) {
  if (const char* dir = std::getenv("SHADESCAN_MODULE_DIR"); dir && *dir)
    return fs::path(dir) / name;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const std::string text = exe.string();
  if (!ec && text.size() > build_dir.size() && text.starts_with(build_dir) &&
      text[build_dir.size()] == '/')
    return fs::path(build_module_dir) / name;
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
