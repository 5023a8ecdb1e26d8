#pragma once
// Files as every folder of shadescan reads and writes them: only regular files are read, and a
// file is published so that a reader sees the old content or the new, never a part of it, and
// the new content survives a power loss once the call returns.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace shadescan {

// Creates `dir` and any missing parents. Throws Error(io) when that fails or when `dir` exists
// and is not a directory.
void ensure_directory(const std::filesystem::path& dir);

// fsync of a directory (so that renames into it are durable) or of a file by name (symlinks not
// followed). Return errno, 0 on success.
int fsync_directory(const std::filesystem::path& dir) noexcept;
int fsync_file(const std::filesystem::path& file) noexcept;

struct ReadLimits {
  std::int64_t max_bytes = std::int64_t{1} << 30;  // larger files are refused unread
  bool follow_symlinks = true;  // false: a symlink is refused, as for inbox inputs
  // Called with the first `head_bytes` bytes (fewer if the file is shorter) and the file's size
  // before the rest is read; it throws to refuse the file. An image's header says how large it
  // is, so a huge or hostile file is refused after reading a few kilobytes, not a gigabyte.
  std::size_t head_bytes = 0;
  std::function<void(std::span<const unsigned char> head, std::int64_t file_size)> check_head = {};
};

// The bytes of a regular file. A fifo, device, socket or directory is never opened (opening a
// fifo blocks, a device may act), checked again after open in case the path was swapped.
// Throws Error(bad_input) "cannot read PATH: why"; what check_head throws, with PATH prefixed.
std::vector<unsigned char> read_regular_file(const std::filesystem::path& path,
                                             const ReadLimits& limits = {});

// Writes `data` to `path` (created 0644, never through a symlink), fsynced when `durable`.
// Throws Error(io) naming the path and the errno text (ENOSPC, EACCES, ...); a failed write
// removes what it had written.
void write_file(const std::filesystem::path& path, std::span<const char> data, bool durable);
inline void write_file(const std::filesystem::path& path, std::string_view data, bool durable) {
  write_file(path, std::span<const char>(data.data(), data.size()), durable);
}

// One file of an atomic write, staged: `data` is written to a hidden temporary file in `staging`
// (default: beside `target`; it must be on target's file system and is where no consumer looks)
// and fsynced. commit() renames it over `target` and fsyncs target's directory; a StagedFile
// never committed removes its temporary file. Several files that must all be written before
// any appears are staged first and committed after. Throws Error(io) naming the path.
class StagedFile {
 public:
  StagedFile(const std::filesystem::path& target, std::string_view data,
             const std::filesystem::path& staging = {});
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// The one atomic write: StagedFile(target, data, staging).commit(). On failure `target` is
// untouched and no temporary file is left.
void write_file_atomic(const std::filesystem::path& target, std::string_view data,
                       const std::filesystem::path& staging = {});

// Throws Error(io) naming the path when write_file_atomic(target, ..) beside it would fail now:
// `target` is a directory, its folder is missing, or no file can be created there (permissions,
// a read-only mount, a full disk). For outputs that must be refused at start rather than at their
// first write; the temporary file it writes to find out is removed before it returns.
void check_writable(const std::filesystem::path& target);

// Renames `staged` (already written and fsynced) over `target`, then fsyncs target's directory
// when `durable`. Throws Error(io) naming both paths; a failed rename removes `staged`.
void commit_file(const std::filesystem::path& staged, const std::filesystem::path& target,
                 bool durable = true);

// The first of NAME, NAME~1, NAME~2, ... for which no DIR/<it><suffix> exists, for every suffix
// given ("" for the name itself): where a quarantine or archive puts an entry without replacing
// one. NAME is first cut to `max_stem` bytes, so that it and its suffixes fit in NAME_MAX.
std::string unused_name(const std::filesystem::path& dir, std::string_view name,
                        std::span<const std::string_view> suffixes, std::size_t max_stem = 240);

// A temporary directory (mkdtemp) inside `parent`, removed with all it holds when it goes away.
class TempDirectory {
 public:
  explicit TempDirectory(const std::filesystem::path& parent);  // throws Error(io)
  ~TempDirectory();
  TempDirectory(const TempDirectory&) = delete;
  TempDirectory& operator=(const TempDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace shadescan
