#pragma once
// How many runs of the daemon died while working on a watch input, kept across restarts in
// processing/.attempts/: the crash-loop guard. One small file per input, named by a hash of the
// input's name (a name near NAME_MAX leaves no room for a suffix) and holding the name, so that
// a hash collision reads as "no attempts yet", never as another input's count.

#include <filesystem>
#include <string>

namespace shadescan {

class AttemptLog {
 public:
  // Creates `dir` when missing; throws Error(io) when it cannot.
  explicit AttemptLog(std::filesystem::path dir);

  int count(const std::string& name) const;
  // Durably (fsynced) before the work starts: a run that dies in the decoder has counted.
  // Throws Error(io) when it cannot be written (a full disk).
  void set(const std::string& name, int count);
  void forget(const std::string& name) noexcept;

 private:
  std::filesystem::path file_of(const std::string& name) const;
  std::filesystem::path dir_;
};

}  // namespace shadescan
