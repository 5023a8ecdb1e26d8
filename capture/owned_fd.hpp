#pragma once
// An owned file descriptor, and the directory fsync that makes a rename durable.

#include <filesystem>
#include <utility>

namespace shadescan {

class OwnedFd {
 public:
  OwnedFd() = default;
  explicit OwnedFd(int fd) : fd_(fd) {}
  OwnedFd(OwnedFd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  OwnedFd& operator=(OwnedFd&& other) noexcept;
  OwnedFd(const OwnedFd&) = delete;
  OwnedFd& operator=(const OwnedFd&) = delete;
  ~OwnedFd();

  int get() const noexcept { return fd_; }
  int release() noexcept { return std::exchange(fd_, -1); }
  explicit operator bool() const noexcept { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// fsync of a directory, so that renames into it survive a power loss. Returns errno, 0 on success.
int fsync_directory(const std::filesystem::path& dir) noexcept;

// fsync of a file by name. Returns errno, 0 on success.
int fsync_file(const std::filesystem::path& file) noexcept;

}  // namespace shadescan
