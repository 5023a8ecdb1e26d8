#include "base/files.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <string>
#include <system_error>

#include "base/error.hpp"
#include "base/owned_fd.hpp"
#include "base/text.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void io_failure(const fs::path& path, const char* what, int err) {
  throw Error(ErrorKind::io, std::string(what) + " " + path.string() + ": " + errno_text(err));
}

[[noreturn]] void unreadable(const fs::path& path, const std::string& why) {
  throw Error(ErrorKind::bad_input, "cannot read " + path.string() + ": " + why);
}

std::string file_kind(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link, not followed";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a fifo";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

int fsync_path(const fs::path& path, int flags) noexcept {
  const OwnedFd fd(::open(path.c_str(), flags | O_RDONLY | O_CLOEXEC));
  if (!fd) return errno;
  return ::fsync(fd.get()) == 0 ? 0 : errno;
}

fs::path directory_of(const fs::path& file) {
  return file.has_parent_path() ? file.parent_path() : fs::path(".");
}

}  // namespace

void ensure_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::io, "cannot create " + dir.string() + ": " + ec.message());
  if (!fs::is_directory(dir, ec))
    throw Error(ErrorKind::io, dir.string() + " exists and is not a directory");
}

int fsync_directory(const fs::path& dir) noexcept { return fsync_path(dir, O_DIRECTORY); }

int fsync_file(const fs::path& file) noexcept { return fsync_path(file, O_NOFOLLOW); }

std::vector<unsigned char> read_regular_file(const fs::path& path, const ReadLimits& limits) {
  struct stat st {};
  const int got = limits.follow_symlinks ? ::stat(path.c_str(), &st) : ::lstat(path.c_str(), &st);
  if (got != 0) unreadable(path, errno_text(errno));
  if (!S_ISREG(st.st_mode)) unreadable(path, file_kind(st.st_mode));
  const int flags =
      O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK | (limits.follow_symlinks ? 0 : O_NOFOLLOW);
  const OwnedFd file(::open(path.c_str(), flags));
  if (!file) unreadable(path, errno_text(errno));
  if (::fstat(file.get(), &st) != 0) unreadable(path, errno_text(errno));
  if (!S_ISREG(st.st_mode)) unreadable(path, file_kind(st.st_mode));
  if (st.st_size > limits.max_bytes)
    unreadable(path, "file of " + std::to_string(st.st_size) + " bytes is over the limit of " +
                         std::to_string(limits.max_bytes));
  std::vector<unsigned char> bytes;
  std::size_t done = 0;
  const auto read_up_to = [&](std::size_t size) {
    bytes.resize(size);
    while (done < bytes.size()) {
      const ssize_t n = ::read(file.get(), bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) unreadable(path, errno_text(errno));
      if (n == 0) break;  // the file shrank while we read: the decoder's checks judge it
      done += static_cast<std::size_t>(n);
    }
    bytes.resize(done);
  };
  const auto size = static_cast<std::size_t>(st.st_size);
  if (limits.check_head) {
    read_up_to(std::min(size, limits.head_bytes));
    try {
      limits.check_head(bytes, st.st_size);
    } catch (const Error& e) {
      throw Error(e.kind(), path.string() + ": " + e.what());
    }
    if (done < std::min(size, limits.head_bytes)) return bytes;  // it shrank: judged as is
  }
  read_up_to(size);
  return bytes;
}

void write_file(const fs::path& path, std::span<const char> data, bool durable) {
  OwnedFd fd(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644));
  if (!fd) io_failure(path, "cannot create", errno);
  const auto fail = [&](const char* what) {
    const int err = errno;
    ::unlink(path.c_str());
    io_failure(path, what, err);
  };
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd.get(), data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("cannot write");
    done += static_cast<std::size_t>(n);
  }
  // Delayed allocation may only report ENOSPC here, at fsync or close.
  if (durable && ::fsync(fd.get()) != 0) fail("cannot fsync");
  if (::close(fd.release()) != 0) fail("cannot close");
}

void commit_file(const fs::path& staged, const fs::path& target, bool durable) {
  if (::rename(staged.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(staged.c_str());
    throw Error(ErrorKind::io, "cannot rename " + staged.string() + " to " + target.string() +
                                   ": " + errno_text(err));
  }
  if (!durable) return;
  const fs::path dir = directory_of(target);
  if (const int err = fsync_directory(dir); err != 0) io_failure(dir, "cannot fsync", err);
}

StagedFile::StagedFile(const fs::path& target, std::string_view data, const fs::path& staging)
    : target_(target) {
  const fs::path dir = staging.empty() ? directory_of(target) : staging;
  // A hidden name with a random part: two writers of one target never share a temporary file,
  // and the "dot files are not inputs" rule of the watch folder and of consumers covers it.
  // The target's name is cut so that the temporary one stays within NAME_MAX (255).
  const std::string name = target.filename().string().substr(0, 200);
  std::string pattern = (dir / ("." + name + ".tmp-XXXXXX")).string();
  const OwnedFd fd(::mkstemp(pattern.data()));
  if (!fd) io_failure(dir, "cannot create a file in", errno);
  temp_ = pattern;
  // mkstemp makes 0600 files; outputs are ordinary files others may read.
  if (::fchmod(fd.get(), 0644) != 0) {
    const int err = errno;
    ::unlink(temp_.c_str());
    io_failure(temp_, "cannot chmod", err);
  }
  write_file(temp_, data, true);  // removes the file itself when it fails
}

StagedFile::~StagedFile() {
  if (!committed_) ::unlink(temp_.c_str());
}

void StagedFile::commit() {
  committed_ = true;  // commit_file removes the temporary file itself when the rename fails
  commit_file(temp_, target_);
}

void write_file_atomic(const fs::path& target, std::string_view data, const fs::path& staging) {
  StagedFile(target, data, staging).commit();
}

void check_writable(const fs::path& target) {
  std::error_code ec;
  // rename(2) cannot replace a directory with a file, and a probe beside it would not tell.
  if (fs::is_directory(target, ec)) throw Error(ErrorKind::io, target.string() + " is a directory");
  // The very write an atomic publish starts with; never committed, so it is removed.
  const StagedFile probe(target, "");
}

std::string unused_name(const fs::path& dir, std::string_view name,
                        std::span<const std::string_view> suffixes, std::size_t max_stem) {
  const std::string stem(name.substr(0, max_stem));
  for (std::uint64_t n = 0;; ++n) {
    const std::string candidate = n == 0 ? stem : stem + "~" + std::to_string(n);
    bool free = true;
    for (const std::string_view suffix : suffixes) {
      struct stat st {};
      if (::lstat((dir / (candidate + std::string(suffix))).c_str(), &st) == 0) free = false;
    }
    if (free) return candidate;
  }
}

TempDirectory::TempDirectory(const fs::path& parent) {
  std::string pattern = (parent / ".shadescan-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw Error(ErrorKind::io, "cannot create a staging directory in '" + parent.string() +
                                   "': " + errno_text(errno));
  path_ = pattern;
}

TempDirectory::~TempDirectory() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

}  // namespace shadescan
