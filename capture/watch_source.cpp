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
#include <map>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "base/files.hpp"
#include "base/owned_fd.hpp"
#include "base/text.hpp"
#include "capture/attempt_log.hpp"
#include "capture/content_key.hpp"
#include "io/image_decode.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A claim that lost a race (a same-named input still in processing/) is retried by this rescan.
constexpr auto rescan_period = std::chrono::seconds(5);
// A file found by a scan, not announced by inotify, whose writer we cannot see (no lease for
// another user's file): taken as still being written while modified this recently.
constexpr auto settle_time = std::chrono::seconds(2);
constexpr std::string_view quarantine_suffixes[] = {"", ".json"};
constexpr std::string_view archive_suffixes[] = {""};
constexpr const char* spool_folders[] = {"out", "tmp", "processing", "done", "failed", "attempts"};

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

// A file's modification time as a time point. Times beyond what the clock's nanosecond count
// holds (year 2262) are clamped, not wrapped: the time only names the frame.
std::chrono::system_clock::time_point mtime_of(const struct stat& st) {
  constexpr std::int64_t limit = 9'000'000'000;  // seconds, year 2255
  const std::int64_t secs = std::clamp<std::int64_t>(st.st_mtim.tv_sec, -limit, limit);
  return std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::seconds(secs) + std::chrono::nanoseconds(st.st_mtim.tv_nsec)));
}

// Whether some process still has the file open for writing. A read lease is refused with EAGAIN
// exactly then (fcntl(2)); where no lease can be taken (another user's file, a file system
// without leases) a recent modification time is taken as the sign instead.
bool being_written(const fs::path& path) {
  const OwnedFd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY));
  if (!fd) return false;  // gone, or a symlink: the claim and the reader judge it
  if (::fcntl(fd.get(), F_SETLEASE, F_RDLCK) == 0) {
    ::fcntl(fd.get(), F_SETLEASE, F_UNLCK);
    return false;
  }
  if (errno == EAGAIN) return true;
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  return std::chrono::system_clock::now() - mtime_of(st) < settle_time;
}

class WatchSource final : public Source {
 public:
  explicit WatchSource(const WatchOptions& options)
      : options_(options),
        attempts_((ensure_folders(options), options.attempts_dir.empty()
                                                ? options.processing.parent_path() / "attempts"
                                                : options.attempts_dir)) {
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
    refuse_inbox_inside_spool();
    inotify_ = OwnedFd(::inotify_init1(IN_NONBLOCK | IN_CLOEXEC));
    if (!inotify_) throw Error(ErrorKind::io, "inotify_init1: " + errno_text(errno));
    if (::inotify_add_watch(inotify_.get(), options_.inbox.c_str(),
                            IN_CLOSE_WRITE | IN_MOVED_TO | IN_ONLYDIR) < 0)
      throw Error(ErrorKind::io,
                  "cannot watch " + options_.inbox.string() + ": " + errno_text(errno));
    // Inputs a previous run claimed but did not finish go first: they are the oldest.
    for (std::string& name : list_names(options_.processing)) resumed_.push_back(std::move(name));
    rescan();  // what is in the inbox now may still be being written: a scan checks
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
        if (std::optional<Frame> frame = take(name)) return frame;
        continue;
      }
      while (!pending_.empty()) {
        std::string name = std::move(pending_.front());
        pending_.pop_front();
        const auto seen = pending_names_.find(name);
        const bool announced = seen != pending_names_.end() && seen->second;
        pending_names_.erase(name);
        if (claim(name, announced)) {
          if (std::optional<Frame> frame = take(name)) return frame;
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
  void hand_out_encoded() override { encoded_ = true; }

  void acknowledge(const Frame& frame, FrameOutcome outcome) override {
    const fs::path claimed = options_.processing / frame.origin;
    std::error_code ec;
    switch (outcome) {
      case FrameOutcome::published:
        if (options_.keep) {
          move_without_replacing(claimed, options_.done, frame.origin, archive_suffixes);
        } else {
          fs::remove(claimed, ec);
          if (ec) set_error("cannot retire " + claimed.string() + ": " + ec.message());
        }
        attempts_.forget(frame.origin);
        break;
      case FrameOutcome::failed:
        quarantine(frame, unused_name(options_.failed, frame.origin, quarantine_suffixes));
        break;
      case FrameOutcome::released:
        // Not a run that died on it: take back the attempt counted when it was taken.
        try {
          attempts_.set(frame.origin, attempts_.count(frame.origin) - 1);
        } catch (const Error& e) {
          set_error(e.what());
        }
        break;
    }
  }

  // Only regular files go into failed/: a symlink there (failed/x.png -> /etc/shadow) is a link
  // a consumer may follow, a fifo one that blocks its reader. Those are removed; their record
  // names them and says what they were.
  void quarantine(const Frame& frame, const std::string& as) override {
    const fs::path claimed = options_.processing / frame.origin;
    struct stat st {};
    if (::lstat(claimed.c_str(), &st) == 0) {
      if (S_ISREG(st.st_mode)) {
        move_without_replacing(claimed, options_.failed, as, quarantine_suffixes);
      } else if (::unlink(claimed.c_str()) != 0 && errno != ENOENT) {
        set_error("cannot remove " + claimed.string() + ": " + errno_text(errno));
      }
    }
    attempts_.forget(frame.origin);
  }

 private:
  // An inbox that is the spool or one of its folders would claim the daemon's own files (or
  // inputs it already claimed) and never settle.
  void refuse_inbox_inside_spool() const {
    std::error_code ec;
    const fs::path inbox = fs::weakly_canonical(options_.inbox, ec);
    const fs::path spool = fs::weakly_canonical(options_.processing.parent_path(), ec);
    const auto inside = [&](const fs::path& dir) {
      const fs::path d = fs::weakly_canonical(dir, ec);
      const auto [end, ignored] = std::mismatch(d.begin(), d.end(), inbox.begin(), inbox.end());
      return end == d.end();
    };
    if (inbox == spool || std::any_of(std::begin(spool_folders), std::end(spool_folders),
                                      [&](const char* f) { return inside(spool / f); }))
      throw Error(ErrorKind::config, "source.inbox: " + options_.inbox.string() +
                                         " is the spool or one of its folders; use a folder of "
                                         "its own, such as <spool>/inbox");
  }

  static bool ensure_folders(const WatchOptions& o) {
    for (const fs::path& dir : {o.inbox, o.processing, o.done, o.failed}) ensure_directory(dir);
    return true;
  }

  // Into `dir` as `name`, or as the first free name~N should that be taken meanwhile: an entry
  // already there (the same name quarantined twice) is never replaced.
  void move_without_replacing(const fs::path& from, const fs::path& dir, std::string name,
                              std::span<const std::string_view> suffixes) {
    for (int tries = 0; tries < 100; ++tries) {
      const fs::path to = dir / name;
      if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return;
      if (errno != EEXIST) {
        set_error("cannot move " + from.string() + " to " + to.string() + ": " + errno_text(errno));
        return;
      }
      name = unused_name(dir, name, suffixes);
    }
  }

  void set_state(SourceState state, const std::string& error) {
    const std::lock_guard lock(mutex_);
    status_.state = state;
    if (!error.empty()) status_.last_error = error;
  }
  void set_error(const std::string& error) {
    const std::lock_guard lock(mutex_);
    status_.last_error = error;
  }

  // `announced`: inotify reported it closed after writing or renamed in, so it is complete.
  void enqueue(std::string name, bool announced) {
    if (is_ignored_input_name(name)) return;
    const auto [at, added] = pending_names_.try_emplace(name, announced);
    if (!added) {
      at->second = at->second || announced;
      return;
    }
    pending_.push_back(std::move(name));
  }

  void rescan() {
    last_scan_ = Clock::now();
    for (std::string& name : list_names(options_.inbox)) enqueue(std::move(name), false);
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
          enqueue(event->name, true);
        }
        at += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
      }
    }
  }

  // The atomic hand-over from writer to daemon. NOREPLACE: a same-named input still in
  // processing/ must not be overwritten; this one waits for a later rescan.
  // A file only a scan found may be one still being written (copied in place, not renamed in):
  // it waits for its writer's close, which inotify announces, or for a later rescan.
  bool claim(const std::string& name, bool announced) {
    const fs::path from = options_.inbox / name;
    struct stat st {};
    if (::lstat(from.c_str(), &st) != 0) return false;  // gone already
    if (S_ISDIR(st.st_mode)) return false;              // folders are not inputs
    // Only a regular file is opened to ask: opening a device may act, and fifos never settle.
    if (!announced && S_ISREG(st.st_mode) && being_written(from)) return false;
    const fs::path to = options_.processing / name;
    if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) != 0) {
      if (errno != ENOENT && errno != EEXIST)
        set_error("cannot claim " + from.string() + ": " + errno_text(errno));
      return false;
    }
    return true;
  }

  // The attempt is counted, durably, before the input is read: a run that dies reading or
  // decoding it has tried it. An input that stopped the daemon `attempts` times is quarantined
  // instead of stopping it forever.
  std::optional<Frame> take(const std::string& name) {
    const fs::path path = options_.processing / name;
    Frame frame;
    frame.origin = name;
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) return std::nullopt;  // retired behind our back
    {
      const std::lock_guard lock(mutex_);
      frame.sequence = status_.captured++;
    }
    // The modification time survives the claim and every restart: with the content key it makes
    // the same input get the same ID however often it is published.
    frame.captured_at = mtime_of(st);
    const int before = attempts_.count(name);
    if (before >= options_.attempts) {
      frame.content_key = content_key(name, {});
      frame.failure = Error(ErrorKind::bad_input, "the daemon stopped " + std::to_string(before) +
                                                      " times while processing this input");
      return frame;
    }
    try {
      attempts_.set(name, before + 1);
    } catch (const Error& e) {
      // A full disk must not stop good inputs; only the crash-loop guard is off meanwhile.
      set_error(std::string(e.what()) + " (attempt not counted)");
    }
    try {
      // Symlinks are never followed and fifos or devices never opened: only a regular file.
      frame.encoded = read_image_file(path, options_.max_pixels, /*follow_symlinks=*/false);
    } catch (const Error& e) {
      frame.failure = e;
    } catch (const std::exception& e) {
      frame.failure = Error(ErrorKind::bad_input, e.what());
    }
    frame.content_key = content_key(name, frame.encoded);
    frame.max_pixels = options_.max_pixels;
    if (!encoded_) decode_frame(frame);
    return frame;
  }

  WatchOptions options_;
  bool encoded_ = false;
  AttemptLog attempts_;
  OwnedFd inotify_;
  std::deque<std::string> resumed_;
  std::deque<std::string> pending_;
  std::map<std::string, bool> pending_names_;  // name -> announced by inotify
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
