#include "capture/attempt_log.hpp"

#include <charconv>
#include <system_error>
#include <vector>

#include "base/files.hpp"
#include "base/hash.hpp"

namespace shadescan {

namespace fs = std::filesystem;

AttemptLog::AttemptLog(fs::path dir) : dir_(std::move(dir)) { ensure_directory(dir_); }

fs::path AttemptLog::file_of(const std::string& name) const {
  Fnv1a h;
  h.add(name);
  return dir_ / h.hex();
}

int AttemptLog::count(const std::string& name) const {
  std::vector<unsigned char> bytes;
  try {
    bytes = read_regular_file(file_of(name), {.max_bytes = 4096, .follow_symlinks = false});
  } catch (const std::exception&) {
    return 0;  // none yet
  }
  const std::string text(bytes.begin(), bytes.end());
  const std::size_t newline = text.find('\n');
  if (newline == std::string::npos || text.substr(newline + 1) != name + "\n") return 0;
  int n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + newline, n);
  return ec == std::errc() && end == text.data() + newline && n > 0 ? n : 0;
}

void AttemptLog::set(const std::string& name, int count) {
  if (count <= 0) {
    forget(name);
    return;
  }
  write_file_atomic(file_of(name), std::to_string(count) + "\n" + name + "\n");
}

void AttemptLog::forget(const std::string& name) noexcept {
  std::error_code ignored;
  fs::remove(file_of(name), ignored);
}

}  // namespace shadescan
