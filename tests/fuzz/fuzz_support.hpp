#pragma once
// What the fuzz targets share: a scratch directory for the readers that take a path, a byte
// reader for the targets whose input is a small header plus a payload, and how a broken
// invariant is reported (abort, so libFuzzer saves the input as a crash).
//
// Every target catches shadescan::Error, the project's one error type for bad input: that is
// the expected answer to garbage. Anything else escaping a target (another exception type, a
// signal, a sanitizer report, a time-out, running out of memory) is a finding.

#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <string>

namespace shadescan::fuzz {

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what.c_str());
  std::abort();
}

// With SHADESCAN_FUZZ_VERBOSE set (e.g. when replaying one reproducer), what an input gave.
inline void note(const std::string& what) {
  static const bool verbose = std::getenv("SHADESCAN_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "fuzz: %s\n", what.c_str());
}

// $TMPDIR/shadescan-fuzz-XXXXXX, one per process, removed at a normal exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/shadescan-fuzz-XXXXXX";
    if (!mkdtemp(templ.data())) fail("mkdtemp " + templ);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_dir(), ignored);
    });
    return std::filesystem::path(templ);
  }();
  return dir;
}

// Writes the bytes to scratch_dir()/name and returns the path.
inline std::filesystem::path scratch_file(const std::string& name,
                                          std::span<const unsigned char> bytes) {
  const std::filesystem::path path = scratch_dir() / name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f && errno == ENOENT) {
    // A campaign runs for hours: a cleaner of $TMPDIR (systemd-tmpfiles, a hand) may have taken
    // the directory, which is no finding of the target's.
    std::error_code ignored;
    std::filesystem::create_directories(scratch_dir(), ignored);
    f = std::fopen(path.c_str(), "wb");
  }
  if (!f) fail("cannot create " + path.string());
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size())
    fail("cannot write " + path.string());
  if (std::fclose(f) != 0) fail("cannot close " + path.string());
  return path;
}

// Takes fixed-size fields off the front of the input; past the end every field reads 0.
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t u8() { return at_ < size_ ? data_[at_++] : 0; }
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (u8() << 8));
  }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::span<const unsigned char> rest() const {
    return {data_ + (at_ < size_ ? at_ : size_), at_ < size_ ? size_ - at_ : 0};
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace shadescan::fuzz
