#pragma once
// The real shadescand as a child process of a camera test: its config file, status.json, the
// records it publishes, and its file descriptors and RSS. The child inherits the test's
// environment, so with the fake preloaded into the test it runs against the fake camera.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>

namespace shadescan::test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

inline fs::path daemon_binary() {
  const char* dir = std::getenv("SHADESCAN_BINARY_DIR");
  return dir == nullptr ? fs::path{} : fs::path(dir) / "daemon" / "shadescand";
}

class Daemon {
 public:
  Daemon(const fs::path& work, const std::string& source_table)
      : spool_(work / "spool"), log_(work / "daemon.log") {
    fs::remove_all(work);
    fs::create_directories(work);
    const fs::path config = work / "shadescan.toml";
    std::ofstream(config) << "[source]\n"
                          << source_table << "\n[output]\nspool = \"" << spool_.string()
                          << "\"\nformats = [\"ply\"]\nkeep = 0\n";
    const std::string binary = daemon_binary().string();
    pid_ = fork();
    if (pid_ == 0) {
      const std::string log = log_.string();
      if (std::freopen(log.c_str(), "w", stderr) == nullptr) _exit(126);
      execl(binary.c_str(), binary.c_str(), "--config", config.c_str(), nullptr);
      _exit(127);
    }
  }
  ~Daemon() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  nlohmann::json status() const {
    std::ifstream in(spool_ / "status.json");
    return nlohmann::json::parse(in, nullptr, false);  // discarded (not an exception) if absent
  }
  std::uint64_t counter(const char* name) const {
    const auto s = status();
    return s.is_object() && s.contains(name) && s[name].is_number() ? s[name].get<std::uint64_t>()
                                                                    : 0;
  }
  std::string text(const char* name) const {
    const auto s = status();
    return s.is_object() && s.contains(name) && s[name].is_string() ? s[name].get<std::string>()
                                                                    : "";
  }
  int records() const {
    int count = 0;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(spool_ / "out", ec)) {
      count += entry.path().extension() == ".json";
    }
    return count;
  }
  int open_fds() const {
    int count = 0;
    std::error_code ec;
    for (fs::directory_iterator it("/proc/" + std::to_string(pid_) + "/fd", ec), end;
         !ec && it != end; it.increment(ec)) {
      ++count;
    }
    return count;
  }
  long rss_kib() const {
    std::ifstream statm("/proc/" + std::to_string(pid_) + "/statm");
    long pages = 0, resident = 0;
    statm >> pages >> resident;
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
  }
  // SIGTERM, then the exit status and how long the exit took (bounded wait, no hang).
  std::pair<int, std::chrono::milliseconds> terminate() {
    const auto start = std::chrono::steady_clock::now();
    kill(pid_, SIGTERM);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() - start > 15s) return {-1, 15s};
      std::this_thread::sleep_for(10ms);
    }
    exited_ = true;
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status),
            std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                                  start)};
  }
  bool running() const { return kill(pid_, 0) == 0 && !exited_; }
  // The daemon's stderr, for a failure message.
  std::string log() const {
    std::ifstream in(log_);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return text.size() > 4000 ? text.substr(text.size() - 4000) : text;
  }

 private:
  fs::path spool_;
  fs::path log_;
  pid_t pid_ = -1;
  bool exited_ = false;
};

}  // namespace shadescan::test
