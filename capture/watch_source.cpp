#include "capture/watch_source.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "base/files.hpp"
#include "base/owned_fd.hpp"
#include "base/text.hpp"
#include "capture/content_key.hpp"
#include "io/image_decode.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Larger inputs are refused unread, as load_image does: no camera frame comes near it.
constexpr std::int64_t max_input_bytes = std::int64_t{1} << 30;
// A claim that lost a race (a same-named input still in processing/) is retried by this rescan.
constexpr auto rescan_period = std::chrono::seconds(5);

// Names straight from readdir/inotify: one path component, never '/', never "." or "..".
std::vector<std::string> list_names(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::string name = it->path().filename().string();
    if (!is_ignored_input_name(name)) names.push_back(std::move(name));
  }
  std::sort(names.begin(), names.end());
  return names;
}

fs::path attempts_file(const fs::path& processing, const std::string& name) {
  return processing / ("." + name + ".attempts");
}

int read_attempts(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  return (in >> n) ? n : 0;
}

class WatchSource final : public Source {
 public:
  explicit WatchSource(const WatchOptions& options) : options_(options) {
    for (const fs::path& dir :
         {options_.inbox, options_.processing, options_.done, options_.failed})
      ensure_directory(dir);
    struct stat inbox {
    }, processing{};
    if (::stat(options_.inbox.c_str(), &inbox) != 0 ||
        ::stat(options_.processing.c_str(), &processing) != 0)
      throw Error(ErrorKind::io,
                  "cannot stat " + options_.inbox.string() + ": " + errno_text(errno));
    if (inbox.st_dev != processing.st_dev)
      throw Error(ErrorKind::config, "source.inbox: " + options_.inbox.string() +
                                         " is not on the file system of the spool (" +
                                         options_.processing.string() +
                                         "): inputs are claimed by rename");
    inotify_ = OwnedFd(::inotify_init1(IN_NONBLOCK | IN_CLOEXEC));
    if (!inotify_) throw Error(ErrorKind::io, "inotify_init1: " + errno_text(errno));
    if (::inotify_add_watch(inotify_.get(), options_.inbox.c_str(),
                            IN_CLOSE_WRITE | IN_MOVED_TO | IN_ONLYDIR) < 0)
      throw Error(ErrorKind::io,
                  "cannot watch " + options_.inbox.string() + ": " + errno_text(errno));
    // Inputs a previous run claimed but did not finish go first: they are the oldest.
    for (std::string& name : list_names(options_.processing)) resumed_.push_back(std::move(name));
    rescan();
    set_state(SourceState::streaming, {});
  }

  std::optional<Frame> next(std::chrono::milliseconds timeout) override {
    const Clock::time_point deadline = Clock::now() + timeout;
    for (;;) {
      drain_events();
      if (Clock::now() - last_scan_ > rescan_period) rescan();
      if (!resumed_.empty()) {
        std::string name = std::move(resumed_.front());
        resumed_.pop_front();
        if (std::optional<Frame> frame = take(name, true)) return frame;
        continue;
      }
      while (!pending_.empty()) {
        std::string name = std::move(pending_.front());
        pending_.pop_front();
        pending_names_.erase(name);
        if (claim(name)) {
          if (std::optional<Frame> frame = take(name, false)) return frame;
        }
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd pfd{inotify_.get(), POLLIN, 0};
      ::poll(&pfd, 1, static_cast<int>(left.count()));
    }
  }

  SourceStatus status() const override {
    const std::lock_guard lock(mutex_);
    return status_;
  }

  bool live() const override { return false; }
  bool quarantines_failures() const override { return true; }

  void acknowledge(const Frame& frame, FrameOutcome outcome) override {
    const fs::path claimed = options_.processing / frame.origin;
    std::error_code ec;
    switch (outcome) {
      case FrameOutcome::published:
        if (options_.keep)
          fs::rename(claimed, options_.done / frame.origin, ec);
        else
          fs::remove(claimed, ec);
        break;
      case FrameOutcome::failed:
        fs::rename(claimed, options_.failed / frame.origin, ec);
        break;
      case FrameOutcome::released:
        break;  // stays claimed; the next run resumes it
    }
    if (ec) set_error("cannot retire " + claimed.string() + ": " + ec.message());
    // A released input keeps its count: it is still the number of runs that died on it.
    if (outcome != FrameOutcome::released) {
      std::error_code ignored;
      fs::remove(attempts_file(options_.processing, frame.origin), ignored);
    }
  }

  // Counted when the work starts, not when the input is claimed: an input that only sat in the
  // queue when the daemon died has not been tried.
  void begin_processing(const Frame& frame) override {
    const fs::path file = attempts_file(options_.processing, frame.origin);
    const int attempts = read_attempts(file) + 1;  // read before the stream truncates the file
    std::ofstream(file, std::ios::trunc) << attempts << '\n';  // best effort: disk may be full
  }

 private:
  void set_state(SourceState state, const std::string& error) {
    const std::lock_guard lock(mutex_);
    status_.state = state;
    if (!error.empty()) status_.last_error = error;
  }
  void set_error(const std::string& error) {
    const std::lock_guard lock(mutex_);
    status_.last_error = error;
  }

  void enqueue(std::string name) {
    if (is_ignored_input_name(name) || pending_names_.contains(name)) return;
    pending_names_.insert(name);
    pending_.push_back(std::move(name));
  }

  void rescan() {
    last_scan_ = Clock::now();
    for (std::string& name : list_names(options_.inbox)) enqueue(std::move(name));
  }

  void drain_events() {
    alignas(inotify_event) char buffer[16384];
    for (;;) {
      const ssize_t n = ::read(inotify_.get(), buffer, sizeof buffer);
      if (n <= 0) return;  // EAGAIN: nothing more queued
      for (ssize_t at = 0; at < n;) {
        const auto* event = reinterpret_cast<const inotify_event*>(buffer + at);
        if (event->mask & IN_Q_OVERFLOW) {
          rescan();  // events were lost: the folder itself is the truth
        } else if (event->len > 0 && !(event->mask & IN_ISDIR)) {
          enqueue(event->name);
        }
        at += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
      }
    }
  }

  // The atomic hand-over from writer to daemon. NOREPLACE: a same-named input still in
  // processing/ must not be overwritten; this one waits for a later rescan.
  bool claim(const std::string& name) {
    const fs::path from = options_.inbox / name;
    struct stat st {};
    if (::lstat(from.c_str(), &st) != 0) return false;  // gone already
    if (S_ISDIR(st.st_mode)) return false;              // folders are not inputs
    const fs::path to = options_.processing / name;
    if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) != 0) {
      if (errno != ENOENT && errno != EEXIST)
        set_error("cannot claim " + from.string() + ": " + errno_text(errno));
      return false;
    }
    return true;
  }

  // An input that crashed the daemon every time it was tried is quarantined instead of crashing
  // it forever.
  std::optional<Error> too_many_attempts(const std::string& name, bool resumed) const {
    const int before = resumed ? read_attempts(attempts_file(options_.processing, name)) : 0;
    if (before < options_.attempts) return std::nullopt;
    return Error(ErrorKind::bad_input, "the daemon stopped " + std::to_string(before) +
                                           " times while processing this input");
  }

  std::optional<Frame> take(const std::string& name, bool resumed) {
    const fs::path path = options_.processing / name;
    Frame frame;
    frame.origin = name;
    frame.captured_at = std::chrono::system_clock::now();
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) return std::nullopt;  // retired behind our back
    {
      const std::lock_guard lock(mutex_);
      frame.sequence = status_.captured++;
    }
    // The modification time survives the claim and every restart: with the content key it makes
    // the same input get the same ID however often it is published.
    frame.captured_at = std::chrono::system_clock::time_point(
        std::chrono::duration_cast<std::chrono::system_clock::duration>(
            std::chrono::seconds(st.st_mtim.tv_sec) +
            std::chrono::nanoseconds(st.st_mtim.tv_nsec)));
    if (std::optional<Error> stop = too_many_attempts(name, resumed)) {
      frame.content_key = content_key(name, {});
      frame.failure = std::move(stop);
      return frame;
    }
    std::vector<unsigned char> bytes;
    try {
      // Symlinks are never followed and fifos or devices never opened: only a regular file.
      bytes = read_regular_file(path, {.max_bytes = max_input_bytes, .follow_symlinks = false});
      frame.bgr = decode_image(bytes, options_.max_pixels);
    } catch (const Error& e) {
      frame.failure = e;
    } catch (const std::exception& e) {
      frame.failure = Error(ErrorKind::bad_input, e.what());
    }
    frame.content_key = content_key(name, bytes);
    return frame;
  }

  WatchOptions options_;
  OwnedFd inotify_;
  std::deque<std::string> resumed_;
  std::deque<std::string> pending_;
  std::set<std::string> pending_names_;
  Clock::time_point last_scan_{};
  mutable std::mutex mutex_;  // status_ is read from the daemon's thread
  SourceStatus status_;
};

}  // namespace

bool is_ignored_input_name(std::string_view name) {
  return name.empty() || name.starts_with(".") || name.ends_with(".part") || name.ends_with(".tmp");
}

std::unique_ptr<Source> make_watch_source(const WatchOptions& options) {
  return std::make_unique<WatchSource>(options);
}

}  // namespace shadescan
