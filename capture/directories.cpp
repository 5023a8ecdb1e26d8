#include "directories.hpp"

#include <string>
#include <system_error>

#include "pipeline/error.hpp"

namespace shadescan {

namespace fs = std::filesystem;

void ensure_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::io, "cannot create " + dir.string() + ": " + ec.message());
  if (!fs::is_directory(dir, ec))
    throw Error(ErrorKind::io, dir.string() + " exists and is not a directory");
}

}  // namespace shadescan
