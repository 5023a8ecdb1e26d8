#pragma once
// The one error type of shadescan: every library throws it, every front (CLI, daemon) catches it
// at one boundary and maps its kind to an exit code or a status record.

#include <stdexcept>
#include <string>

namespace shadescan {

enum class ErrorKind {
  usage,      // bad command line or parameter value
  bad_input,  // unreadable, not an image, truncated, empty, too large
  no_object,  // the image holds nothing to reconstruct
  config,     // invalid configuration file
  io,         // a file system operation failed (ENOSPC, EACCES, ...)
  device,     // a capture device failed
  internal,   // a defect: an exception that is not an Error, caught at a front's boundary
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

// Short stable name of a kind, as used in JSON records ("bad_input", ...).
const char* to_string(ErrorKind kind) noexcept;

}  // namespace shadescan
