#include "owned_fd.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

namespace shadescan {

OwnedFd& OwnedFd::operator=(OwnedFd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

OwnedFd::~OwnedFd() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

int fsync_path(const std::filesystem::path& path, int flags) noexcept {
  const OwnedFd fd(::open(path.c_str(), flags | O_RDONLY | O_CLOEXEC));
  if (!fd) return errno;
  return ::fsync(fd.get()) == 0 ? 0 : errno;
}

}  // namespace

int fsync_directory(const std::filesystem::path& dir) noexcept {
  return fsync_path(dir, O_DIRECTORY);
}

int fsync_file(const std::filesystem::path& file) noexcept { return fsync_path(file, O_NOFOLLOW); }

}  // namespace shadescan
