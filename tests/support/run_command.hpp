#pragma once
// Runs one of the project's binaries to completion and keeps what it printed, for tests that
// check a command the way a user or script sees it: exit code, stdout, stderr.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"

namespace shadescan::test {

struct CommandResult {
  int exit_code = -1;  // -signal when the command was killed by one
  std::string out;
  std::string err;
};

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A built binary of the project, e.g. binary_path("cli/shadescan").
inline fs::path binary_path(const std::string& relative) {
  const char* dir = std::getenv("SHADESCAN_BINARY_DIR");
  return fs::path(dir ? dir : ".") / relative;
}

inline fs::path source_path(const std::string& relative) {
  const char* dir = std::getenv("SHADESCAN_SOURCE_DIR");
  return fs::path(dir ? dir : ".") / relative;
}

inline CommandResult run_command(const std::vector<std::string>& args) {
  TempDir io;
  const fs::path out = io / "stdout", err = io / "stderr";
  std::vector<std::string> owned(args);
  std::vector<char*> argv;
  for (auto& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT, 0600);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT, 0600);
  CommandResult result;
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) == 0) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }
  posix_spawn_file_actions_destroy(&actions);
  result.out = read_file(out);
  result.err = read_file(err);
  return result;
}

// The `shadescan` command line tool with these arguments.
inline CommandResult run_shadescan(std::vector<std::string> args) {
  args.insert(args.begin(), binary_path("cli/shadescan").string());
  return run_command(args);
}

}  // namespace shadescan::test
