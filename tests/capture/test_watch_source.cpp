// The watch source: backlog and inotify, claims by rename, retirement on acknowledge, resume and
// quarantine after repeated crashes, symlinks never followed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

#include "capture/content_key.hpp"
#include "capture/watch_source.hpp"
#include "support.hpp"
#include "support/error_kind.hpp"

namespace shadescan {
namespace {

using namespace std::chrono_literals;
using test::names;
using test::TempDir;
namespace fs = std::filesystem;

struct Folders {
  TempDir dir;
  WatchOptions options() const {
    return {.inbox = dir / "inbox",
            .processing = dir / "processing",
            .done = dir / "done",
            .failed = dir / "failed"};
  }
};

std::optional<Frame> next_frame(Source& s, std::chrono::milliseconds wait = 2000ms) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::optional<Frame> f = s.next(100ms)) return f;
  }
  return std::nullopt;
}

TEST(WatchSource, CreatesFoldersClaimsBacklogInNameOrderAndIgnoresWriterNames) {
  Folders f;
  std::filesystem::create_directories(f.dir / "inbox");
  test::write_disc(f.dir / "inbox" / "b.png", 2);
  test::write_disc(f.dir / "inbox" / "a.png", 1);
  test::write_disc(f.dir / "inbox" / ".a.png", 3);
  test::write_disc(f.dir / "inbox" / "c.png.part", 4);
  test::write_disc(f.dir / "inbox" / "d.tmp", 5);
  const auto source = make_watch_source(f.options());
  EXPECT_FALSE(source->live());
  for (const char* dir : {"processing", "done", "failed"})
    EXPECT_TRUE(std::filesystem::is_directory(f.dir / dir)) << dir;
  std::optional<Frame> a = next_frame(*source);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->origin, "a.png");
  EXPECT_FALSE(a->failure);
  EXPECT_EQ(a->bgr.size(), cv::Size(160, 160));
  EXPECT_EQ(a->content_key.size(), 16u);
  EXPECT_TRUE(std::filesystem::exists(f.dir / "processing" / "a.png"));
  std::optional<Frame> b = next_frame(*source);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->origin, "b.png");
  EXPECT_FALSE(next_frame(*source, 300ms));
  EXPECT_EQ(names(f.dir / "inbox"), (std::vector<std::string>{".a.png", "c.png.part", "d.tmp"}));

  source->acknowledge(*a, FrameOutcome::published);  // after = "delete"
  source->acknowledge(*b, FrameOutcome::failed);
  EXPECT_TRUE(names(f.dir / "processing").empty());
  EXPECT_TRUE(names(f.dir / "done").empty());
  EXPECT_EQ(names(f.dir / "failed"), std::vector<std::string>{"b.png"});
}

TEST(WatchSource, PicksUpInputsRenamedOrWrittenIntoTheInbox) {
  Folders f;
  WatchOptions o = f.options();
  o.keep = true;
  const auto source = make_watch_source(o);
  EXPECT_FALSE(source->next(50ms));
  test::drop_into(f.dir / "inbox", "renamed.png", 1);
  std::optional<Frame> frame = next_frame(*source);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->origin, "renamed.png");
  source->acknowledge(*frame, FrameOutcome::published);
  EXPECT_EQ(names(f.dir / "done"), std::vector<std::string>{"renamed.png"});  // after = "keep"

  test::write_disc(f.dir / "inbox" / "written.png", 2);  // IN_CLOSE_WRITE
  frame = next_frame(*source);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->origin, "written.png");
}

TEST(WatchSource, ResumesClaimedInputsFirstAndKeepsTheirIdentity) {
  Folders f;
  std::filesystem::path first_path;
  std::string key;
  std::chrono::system_clock::time_point captured;
  {
    const auto source = make_watch_source(f.options());
    test::drop_into(f.dir / "inbox", "x.png", 1);
    std::optional<Frame> frame = next_frame(*source);
    ASSERT_TRUE(frame);
    key = frame->content_key;
    captured = frame->captured_at;
    // No acknowledge: the daemon died with it.
  }
  test::drop_into(f.dir / "inbox", "a.png", 2);
  const auto source = make_watch_source(f.options());
  std::optional<Frame> frame = next_frame(*source);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->origin, "x.png");  // before a.png, though a sorts first
  EXPECT_EQ(frame->content_key, key);
  EXPECT_EQ(frame->captured_at, captured);
  EXPECT_FALSE(frame->failure);
  frame = next_frame(*source);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->origin, "a.png");
}

// Issue 11: clean stops (the spool full, SIGTERM) counted as attempts, so a good input was
// quarantined after five restarts. A released input takes its attempt back.
TEST(WatchSource, ReleasedInputsCountNoAttempt) {
  Folders f;
  WatchOptions o = f.options();
  o.attempts = 1;
  for (int run = 0; run < 4; ++run) {
    const auto source = make_watch_source(o);
    if (run == 0) test::drop_into(f.dir / "inbox", "x.png", 1);
    std::optional<Frame> frame = next_frame(*source);
    ASSERT_TRUE(frame);
    EXPECT_FALSE(frame->failure) << "run " << run;
    source->acknowledge(*frame, FrameOutcome::released);
  }
  EXPECT_EQ(names(f.dir / "processing"), std::vector<std::string>{"x.png"});
}

// The attempt is counted when the input is taken, before it is read or decoded (issue 11: a
// crash in the decoder was never counted): a run that dies after next() has tried it.
void expect_quarantined_after_deaths(const std::string& name) {
  Folders f;
  WatchOptions o = f.options();
  o.attempts = 2;
  for (int run = 0; run < 2; ++run) {
    const auto source = make_watch_source(o);
    if (run == 0) test::drop_into(f.dir / "inbox", name, 1);
    std::optional<Frame> frame = next_frame(*source);
    ASSERT_TRUE(frame);
    EXPECT_FALSE(frame->failure) << "run " << run;
    // No acknowledge: the run dies working on it.
  }
  const auto source = make_watch_source(o);
  std::optional<Frame> frame = next_frame(*source);
  ASSERT_TRUE(frame);
  ASSERT_TRUE(frame->failure);
  EXPECT_NE(std::string(frame->failure->what()).find("stopped 2 times"), std::string::npos)
      << frame->failure->what();
  source->acknowledge(*frame, FrameOutcome::failed);
  EXPECT_EQ(names(f.dir / "failed"), std::vector<std::string>{name.substr(0, 240)});
  EXPECT_TRUE(names(f.dir / "processing").empty());
  EXPECT_TRUE(names(f.dir / "attempts").empty());  // the count went with it
}

TEST(WatchSource, InputThatKeepsStoppingTheDaemonIsQuarantined) {
  expect_quarantined_after_deaths("crash.png");
}

// Issue 11: a name of >= 246 bytes left no room for ".<name>.attempts" and the guard was off.
TEST(WatchSource, CrashGuardHoldsForNamesAtNameMax) {
  expect_quarantined_after_deaths(std::string(245, 'n') + ".png");  // 249 bytes
}

// Issue 11: the rescan claimed a file still being written and quarantined it as truncated.
TEST(WatchSource, FileStillBeingWrittenIsNotClaimedUntilClosed) {
  Folders f;
  std::filesystem::create_directories(f.dir / "inbox");
  test::write_disc(f.dir / "whole.png", 1);
  const std::string bytes = [&] {
    std::ifstream in(f.dir / "whole.png", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  const fs::path path = f.dir / "inbox" / "slow.png";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::write(fd, bytes.data(), bytes.size() / 2), static_cast<ssize_t>(bytes.size() / 2));
  const auto source = make_watch_source(f.options());  // its first scan sees the half file
  EXPECT_FALSE(next_frame(*source, 600ms));
  EXPECT_EQ(names(f.dir / "inbox"), std::vector<std::string>{"slow.png"});
  const std::size_t rest = bytes.size() - bytes.size() / 2;
  ASSERT_EQ(::write(fd, bytes.data() + bytes.size() / 2, rest), static_cast<ssize_t>(rest));
  ::close(fd);
  std::optional<Frame> frame = next_frame(*source);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->origin, "slow.png");
  EXPECT_FALSE(frame->failure) << frame->failure->what();
}

// Issue 11: quarantine overwrote inputs of the same name; kept inputs likewise in done/.
TEST(WatchSource, QuarantineAndDoneNeverReplaceEarlierInputs) {
  Folders f;
  WatchOptions o = f.options();
  o.keep = true;
  const auto source = make_watch_source(o);
  for (int round = 0; round < 2; ++round) {
    test::write_text(f.dir / "inbox" / "bad.png", "not an image " + std::to_string(round));
    std::optional<Frame> bad = next_frame(*source);
    ASSERT_TRUE(bad);
    ASSERT_TRUE(bad->failure);
    source->quarantine(*bad, "bad.png");  // round 1: a name that is taken by now
    test::drop_into(f.dir / "inbox", "good.png", round + 1);
    std::optional<Frame> good = next_frame(*source);
    ASSERT_TRUE(good);
    source->acknowledge(*good, FrameOutcome::published);
  }
  EXPECT_EQ(names(f.dir / "failed"), (std::vector<std::string>{"bad.png", "bad.png~1"}));
  EXPECT_EQ(names(f.dir / "done"), (std::vector<std::string>{"good.png", "good.png~1"}));
}

// Issue 11 (low): an mtime after 2262 wrapped the nanosecond clock into the past.
TEST(WatchSource, FarFutureModificationTimeIsClampedNotWrapped) {
  Folders f;
  std::filesystem::create_directories(f.dir / "inbox");
  test::write_disc(f.dir / "future.png", 1);
  const timespec times[2] = {{0, UTIME_OMIT}, {10'000'000'000, 0}};  // year 2286
  ASSERT_EQ(::utimensat(AT_FDCWD, (f.dir / "future.png").c_str(), times, 0), 0);
  std::filesystem::rename(f.dir / "future.png", f.dir / "inbox" / "future.png");
  const auto source = make_watch_source(f.options());
  std::optional<Frame> frame = next_frame(*source);
  ASSERT_TRUE(frame);
  const auto year_2200 = std::chrono::system_clock::time_point(std::chrono::seconds(7'258'118'400));
  EXPECT_GT(frame->captured_at, year_2200);
}

TEST(WatchSource, InboxInsideTheSpoolIsRefused) {
  Folders f;
  for (const char* inbox : {"", "out", "processing", "failed/x"}) {
    WatchOptions o = f.options();
    o.inbox = f.dir / inbox;
    EXPECT_EQ(test::thrown_kind([&] { make_watch_source(o); }), ErrorKind::config) << inbox;
  }
}

TEST(WatchSource, SymlinksAreNotFollowedAndBadFilesAreFailedFrames) {
  Folders f;
  std::filesystem::create_directories(f.dir / "inbox");
  test::write_disc(f.dir / "target.png", 1);
  std::filesystem::create_symlink(f.dir / "target.png", f.dir / "inbox" / "link.png");
  test::write_text(f.dir / "inbox" / "text.png", "hello");
  test::write_text(f.dir / "inbox" / "zero.png", "");
  std::filesystem::create_directory(f.dir / "inbox" / "folder");
  const auto source = make_watch_source(f.options());
  std::map<std::string, Frame> frames;
  while (std::optional<Frame> frame = next_frame(*source, 500ms)) frames[frame->origin] = *frame;
  ASSERT_EQ(frames.size(), 3u);
  for (auto& [name, frame] : frames) {
    ASSERT_TRUE(frame.failure) << name;
    EXPECT_EQ(frame.failure->kind(), ErrorKind::bad_input);
    source->acknowledge(frame, FrameOutcome::failed);
  }
  EXPECT_NE(std::string(frames["link.png"].failure->what()).find("symbolic link"),
            std::string::npos);
  // Issue 11: the link itself went to failed/, where a consumer may follow it.
  EXPECT_EQ(names(f.dir / "failed"), (std::vector<std::string>{"text.png", "zero.png"}));
  EXPECT_FALSE(std::filesystem::exists(f.dir / "processing" / "link.png"));
  EXPECT_TRUE(std::filesystem::exists(f.dir / "target.png"));
  EXPECT_TRUE(std::filesystem::is_directory(f.dir / "inbox" / "folder"));  // folders are left
}

TEST(WatchSource, InboxThatCannotBeCreatedNamesThePath) {
  Folders f;
  test::write_text(f.dir / "file", "x");
  WatchOptions o = f.options();
  o.inbox = f.dir / "file" / "inbox";
  try {
    make_watch_source(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::io);
    EXPECT_NE(std::string(e.what()).find(o.inbox.string()), std::string::npos) << e.what();
  }
}

TEST(ContentKey, DependsOnNameAndBytesOnly) {
  const std::vector<unsigned char> a = {1, 2, 3}, b = {1, 2, 4};
  EXPECT_EQ(content_key("x.png", a), content_key("x.png", a));
  EXPECT_NE(content_key("x.png", a), content_key("x.png", b));
  EXPECT_NE(content_key("x.png", a), content_key("y.png", a));
  EXPECT_EQ(content_key("x", a).size(), 16u);
}

TEST(IgnoredNames, WriterNamesAndDotFiles) {
  for (const char* n : {".x.png", "x.png.part", "x.tmp", ""})
    EXPECT_TRUE(is_ignored_input_name(n)) << n;
  for (const char* n : {"x.png", "part", "x.tmp.png"}) EXPECT_FALSE(is_ignored_input_name(n)) << n;
}

}  // namespace
}  // namespace shadescan
