// Fault tests of the real shadescand: repeated kill -9 during ingestion, a full disk, a spool
// path that cannot be created. Every wait is bounded.
#include <fcntl.h>
#include <gtest/gtest.h>

#include <sys/mount.h>
#include <unistd.h>
#include <algorithm>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <map>
#include <random>
#include <set>

#include "support.hpp"

namespace shadescan::test {
namespace {

using namespace std::chrono_literals;

std::string watch_config(const fs::path& spool, const std::string& formats) {
  return "[source]\nkind = \"watch\"\n[output]\nspool = \"" + spool.string() +
         "\"\nformats = " + formats + "\n";
}

// Inputs still waiting or claimed: what the daemon has not retired yet.
std::size_t unfinished(const fs::path& spool) {
  std::size_t n = 0;
  for (const char* dir : {"inbox", "processing"})
    for (const std::string& name : names(spool / dir))
      if (name[0] != '.') ++n;
  return n;
}

TEST(Faults, RepeatedKill9DuringIngestionLosesAndDuplicatesNothing) {
  TempDir dir;
  const fs::path spool = dir / "spool", inbox = spool / "inbox";
  fs::create_directories(inbox);
  write_text(dir / "cfg.toml", watch_config(spool, "[\"om\", \"ply\"]"));
  constexpr int inputs = 40;
  std::set<std::string> expected;
  auto drop = [&](int i) {
    char name[32];
    std::snprintf(name, sizeof name, "in%02d.png", i);
    drop_into(inbox, name, i, 280);
    expected.insert(name);
  };
  for (int i = 0; i < inputs / 2; ++i) drop(i);

  const unsigned seed = std::random_device{}();
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> delay_ms(0, 250);
  int next = inputs / 2;
  for (int round = 0; round < 4; ++round) {
    DaemonProcess daemon(dir / "cfg.toml", dir / "log");
    ASSERT_TRUE(daemon.started());
    for (int k = 0; k < 5; ++k) drop(next++);  // more inputs arrive while it runs
    // Kill while it ingests, not while it starts: once this run has published something.
    const std::size_t before = names(spool / "out", ".json").size();
    ASSERT_TRUE(wait_until([&] { return names(spool / "out", ".json").size() > before; }, 30s))
        << daemon.log();
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(random)));
    daemon.signal(SIGKILL);
    ASSERT_EQ(daemon.wait(5s), -SIGKILL) << "seed " << seed;
  }
  ASSERT_EQ(next, inputs);
  std::cout << "after 4 kills: " << names(spool / "out", ".json").size() << " records, "
            << unfinished(spool) << " inputs unfinished, " << names(spool / "processing").size()
            << " entries in processing/\n";

  DaemonProcess daemon(dir / "cfg.toml", dir / "last-log");
  // SIGTERM before the daemon has blocked it would kill it by the default action: wait for it.
  ASSERT_TRUE(wait_until([&] { return daemon.log().find("spool") != std::string::npos; }, 30s));
  ASSERT_TRUE(wait_until([&] { return unfinished(spool) == 0; }, 60s)) << "seed " << seed << "\n"
                                                                       << daemon.log();
  daemon.signal(SIGTERM);
  ASSERT_EQ(daemon.wait(5s), 0) << daemon.log();

  std::map<std::string, int> published;  // input -> records
  std::set<std::string> ids;
  for (const std::string& n : names(spool / "out", ".json")) {
    const nlohmann::json r = read_json(spool / "out" / n);
    EXPECT_TRUE(r["ok"].get<bool>()) << r.dump();
    ++published[r["input"]];
    EXPECT_TRUE(ids.insert(r["id"]).second) << "duplicate id " << r["id"];
    for (const auto& f : r["files"]) EXPECT_TRUE(fs::exists(spool / "out" / f.get<std::string>()));
  }
  EXPECT_EQ(published.size(), expected.size()) << "seed " << seed;
  for (const std::string& name : expected)
    EXPECT_EQ(published[name], 1) << name << " seed " << seed;
  EXPECT_EQ(names(spool / "out", ".om").size(), expected.size());
  EXPECT_EQ(names(spool / "out", ".ply").size(), expected.size());
  EXPECT_TRUE(names(spool / "failed").empty()) << "seed " << seed;
  EXPECT_TRUE(names(spool / "processing").empty());
}

// A tmpfs of its own, so that filling it fills nothing else. Unmounted on every path.
class SmallTmpfs {
 public:
  SmallTmpfs(const fs::path& at, const std::string& size) : at_(at) {
    fs::create_directories(at);
    mounted_ = ::mount("tmpfs", at.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
    if (!mounted_) error_ = std::strerror(errno);
  }
  ~SmallTmpfs() {
    if (mounted_) ::umount2(at_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  fs::path at_;
  bool mounted_ = false;
  std::string error_;
};

// Fills the file system holding `path` until ENOSPC, then gives back `spare` bytes.
void fill(const fs::path& path, off_t spare) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  const std::vector<char> block(65536, 'x');
  off_t written = 0;
  for (;;) {
    const ssize_t n = ::write(fd, block.data(), block.size());
    if (n <= 0) break;
    written += n;
  }
  ASSERT_EQ(errno, ENOSPC);
  ASSERT_EQ(::ftruncate(fd, written > spare ? written - spare : 0), 0);
  ::close(fd);
}

TEST(Faults, FullDiskLeavesNoPartialFilesKeepsInputsAndResumes) {
  TempDir dir;
  const SmallTmpfs fs_(dir / "mnt", "3m");
  if (!fs_.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << fs_.error();
  const fs::path spool = dir / "mnt" / "spool", inbox = spool / "inbox";
  fs::create_directories(inbox);
  for (int i = 0; i < 3; ++i) drop_into(inbox, "in" + std::to_string(i) + ".png", i, 320);
  // Room for status.json and the claim markers, not for one model in three formats.
  fill(dir / "mnt" / "filler", 32 * 1024);
  write_text(dir / "cfg.toml", watch_config(spool, "[\"om\", \"ply\", \"obj\"]"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_TRUE(wait_until(
      [&] {
        if (!fs::exists(spool / "status.json")) return false;
        try {
          return read_json(spool / "status.json")["state"] == "blocked";
        } catch (const std::exception&) {
          return false;
        }
      },
      20s))
      << daemon.log();
  const nlohmann::json status = read_json(spool / "status.json");
  EXPECT_NE(status["last_error"].get<std::string>().find("No space left"), std::string::npos)
      << status.dump();
  EXPECT_TRUE(names(spool / "out").empty()) << "partial files in out/";
  // A worker may still be staging the frame it had when the disk filled; its failed staging
  // leaves nothing behind.
  EXPECT_TRUE(wait_until(
      [&] {
        const std::vector<std::string> left = names(spool / "tmp");
        return std::all_of(left.begin(), left.end(),
                           [](const std::string& n) { return n == "status.json"; });
      },
      5s))
      << "staging left behind in tmp/";
  EXPECT_EQ(unfinished(spool), 3u) << "inputs must be kept";
  EXPECT_TRUE(names(spool / "failed").empty());

  fs::remove(dir / "mnt" / "filler");  // space returns
  ASSERT_TRUE(wait_until([&] { return names(spool / "out", ".json").size() == 3; }, 20s))
      << daemon.log();
  ASSERT_TRUE(wait_until([&] { return unfinished(spool) == 0; }, 10s));
  EXPECT_EQ(names(spool / "out", ".om").size(), 3u);
  EXPECT_EQ(names(spool / "out", ".obj").size(), 3u);
  ASSERT_TRUE(
      wait_until([&] { return read_json(spool / "status.json")["state"] == "running"; }, 5s));
  daemon.signal(SIGTERM);
  EXPECT_EQ(daemon.wait(5s), 0) << daemon.log();
  EXPECT_EQ(read_json(spool / "status.json")["frames_published"], 3);
}

TEST(Faults, SpoolThatCannotBeCreatedIsAnErrorNamingThePath) {
  TempDir dir;
  write_text(dir / "file", "a regular file where a folder should be");
  const fs::path spool = dir / "file" / "spool";
  write_text(dir / "cfg.toml", watch_config(spool, "[\"om\"]"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  EXPECT_EQ(daemon.wait(10s), 1);
  EXPECT_NE(daemon.log().find(spool.string()), std::string::npos) << daemon.log();
  EXPECT_NE(daemon.log().find("<3>"), std::string::npos);
}

}  // namespace
}  // namespace shadescan::test
