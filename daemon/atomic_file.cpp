#include "atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "capture/owned_fd.hpp"
#include "pipeline/error.hpp"

namespace shadescan {
namespace {

[[noreturn]] void io_failure(const std::filesystem::path& path, const char* what, int err) {
  throw Error(ErrorKind::io, std::string(what) + " " + path.string() + ": " + std::strerror(err));
}

}  // namespace

void write_file(const std::filesystem::path& path, std::string_view data, bool durable) {
  OwnedFd fd(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644));
  if (!fd) io_failure(path, "cannot create", errno);
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd.get(), data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::unlink(path.c_str());
      io_failure(path, "cannot write", err);
    }
    done += static_cast<std::size_t>(n);
  }
  // Delayed allocation may only report ENOSPC here, at fsync or close.
  if (durable && ::fsync(fd.get()) != 0) {
    const int err = errno;
    ::unlink(path.c_str());
    io_failure(path, "cannot fsync", err);
  }
  if (::close(fd.release()) != 0) {
    const int err = errno;
    ::unlink(path.c_str());
    io_failure(path, "cannot close", err);
  }
}

void replace_file(const std::filesystem::path& staging, const std::filesystem::path& target,
                  std::string_view data, bool durable) {
  write_file(staging, data, durable);
  if (::rename(staging.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(staging.c_str());
    io_failure(target, "cannot rename into", err);
  }
  if (durable) {
    if (const int err = fsync_directory(target.parent_path()); err != 0)
      io_failure(target.parent_path(), "cannot fsync", err);
  }
}

}  // namespace shadescan
