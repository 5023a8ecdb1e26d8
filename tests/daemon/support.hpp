#pragma once
// Shared by the daemon, capture and config tests: generated input images, and the real
// shadescand binary run as a child process with bounded waits. Temporary folders (TempDir) and
// read_file come from tests/support.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace shadescan::test {

namespace fs = std::filesystem;

// A shaded bright disc on a dark background, the kind of picture the pipeline reconstructs; `n`
// moves and sizes it so that every input has its own content.
inline cv::Mat disc_image(int n, int size = 160) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(20, 20, 20));
  const cv::Point centre(size / 2 + (n % 7) - 3, size / 2 + (n % 5) - 2);
  const int radius = size / 3 + (n % 4);
  for (int r = radius; r > 0; r -= 2) {
    const int level = 120 + 130 * (radius - r) / radius;  // brighter towards the middle
    cv::circle(img, centre, r, cv::Scalar(level / 2, level, level), cv::FILLED);
  }
  return img;
}

// Encoded by the file's extension when it is .jpg/.jpeg/.bmp, as PNG otherwise (a.part, b.tmp).
inline void write_disc(const fs::path& path, int n, int size = 160) {
  const std::string ext = path.extension().string();
  const bool named = ext == ".jpg" || ext == ".jpeg" || ext == ".bmp";
  std::vector<unsigned char> bytes;
  if (!cv::imencode(named ? ext : ".png", disc_image(n, size), bytes))
    throw std::runtime_error("cannot encode " + path.string());
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// Writers are expected to write-then-rename; tests do the same so no half file is ever seen.
inline void drop_into(const fs::path& inbox, const std::string& name, int n, int size = 160) {
  // A short writer name, so that inputs of names up to NAME_MAX can be dropped.
  const fs::path part = inbox / ".incoming.part.png";
  write_disc(part, n, size);
  fs::rename(part, inbox / name);
}

inline void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline nlohmann::json read_json(const fs::path& path) {
  return nlohmann::json::parse(read_file(path));
}

// Names in a folder with the given suffix ("" = all), sorted.
inline std::vector<std::string> names(const fs::path& dir, const std::string& suffix = "") {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.size() >= suffix.size() &&
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(n);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Polls `done` every 20 ms for at most `timeout`.
inline bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

inline fs::path daemon_binary() {
  // The build bakes the folders in as well: gtest_discover_tests passes only the first entry of
  // a list-valued ENVIRONMENT property.
  const char* dir = std::getenv("SHADESCAN_BINARY_DIR");
  return fs::path(dir ? dir : SHADESCAN_TEST_BINARY_DIR) / "daemon" / "shadescand";
}

inline fs::path source_dir() {
  const char* dir = std::getenv("SHADESCAN_SOURCE_DIR");
  return fs::path(dir ? dir : SHADESCAN_TEST_SOURCE_DIR);
}

// The real shadescand, its stderr captured into a file. Killed (SIGKILL) if still running when
// the object goes away, so that a failing test never leaves a daemon behind.
class DaemonProcess {
 public:
  DaemonProcess(const fs::path& config, const fs::path& log, std::vector<std::string> extra = {})
      : log_(log) {
    std::vector<std::string> args = {daemon_binary().string(), "--config", config.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    // The test runner may block signals; the daemon must start with a clean mask.
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    if (posix_spawn(&pid_, argv[0], &actions, &attr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
  ~DaemonProcess() {
    if (pid_ > 0 && !status_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;

  bool started() const { return pid_ > 0; }
  // Whether the process blocks `sig` now (its main thread's mask, /proc/PID/status SigBlk).
  bool blocks(int sig) const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("SigBlk:", 0) != 0) continue;
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return ((mask >> (sig - 1)) & 1) != 0;
    }
    return false;
  }
  void signal(int sig) const {
    if (pid_ > 0 && !status_) ::kill(pid_, sig);
  }
  bool running() {
    poll();
    return pid_ > 0 && !status_;
  }
  // Exit status, or -signal when killed; nullopt when still running after `timeout`.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    wait_until([&] { return !running(); }, timeout);
    return status_;
  }
  std::string log() const { return read_file(log_); }

 private:
  void poll() {
    if (pid_ <= 0 || status_) return;
    int raw = 0;
    if (::waitpid(pid_, &raw, WNOHANG) == pid_)
      status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : -WTERMSIG(raw);
  }

  pid_t pid_ = -1;
  fs::path log_;
  std::optional<int> status_;
};

}  // namespace shadescan::test
