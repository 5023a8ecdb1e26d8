// shadescand's lifetime under stop requests and long frames (issue 11 deliverable 4, issue 10
// item 2): SIGTERM at any moment of start-up, during a frame that runs for half a minute, and
// frames published in capture order by several pipeline workers. Every wait is bounded.
#include <gtest/gtest.h>

#include <regex>
#include <thread>

#include "support.hpp"

namespace shadescan::test {
namespace {

using namespace std::chrono_literals;

std::string watch_config(const fs::path& dir, const std::string& pipeline) {
  return "[source]\nkind = \"watch\"\ninbox = \"" + (dir / "inbox").string() + "\"\n[pipeline]\n" +
         pipeline + "\n[output]\nspool = \"" + (dir / "spool").string() + "\"\n";
}

// The signals are blocked by the launcher's first code (daemon/launcher.cpp), so a SIGTERM that
// comes while the daemon's libraries load, while it reads its configuration or opens the spool
// waits for the loop, which then stops cleanly. Only a signal sent before the launcher ran its
// first instruction kills it: nothing in a process can catch that one, and systemd counts
// death by SIGTERM as a clean stop. That window is the dynamic loader's start of the launcher
// (a few ms; more on a loaded machine, and under the sanitizers, whose runtime starts first):
// a death by SIGTERM is allowed only when the signal went out while the process did not yet
// block it, and 100 ms after exec the launcher must have blocked it.
TEST(Lifecycle, SigtermAtAnyMomentOfStartUpIsAnsweredWithExitZero) {
  TempDir dir;
  write_text(dir / "cfg.toml", watch_config(dir.path(), ""));
  for (const int delay_ms : {0, 10, 50, 100, 300}) {
    DaemonProcess daemon(dir / "cfg.toml", dir / "log");
    ASSERT_TRUE(daemon.started());
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    const bool blocked = daemon.blocks(SIGTERM);
    if (delay_ms >= 100) {
      EXPECT_TRUE(blocked) << "SIGTERM not blocked " << delay_ms << " ms after exec";
    }
    const auto sent = std::chrono::steady_clock::now();
    daemon.signal(SIGTERM);
    const std::optional<int> code = daemon.wait(5s);
    ASSERT_TRUE(code) << "still running 5 s after SIGTERM at " << delay_ms << " ms";
    EXPECT_LT(std::chrono::steady_clock::now() - sent, 5s);
    if (!blocked && *code == -SIGTERM) continue;  // sent before the launcher's first instruction
    EXPECT_EQ(*code, 0) << "SIGTERM at " << delay_ms << " ms\n" << daemon.log();
  }
}

// Issue 11: the pipeline ran on the thread that writes status.json, pings the watchdog and reads
// signals; a 28 s frame froze all three. A frame of half a minute now: status.json stays fresh,
// SIGTERM is answered within 5 s, and the unfinished input stays claimed for the next run
// without counting an attempt.
TEST(Lifecycle, LongFrameKeepsStatusFreshAndSigtermAbandonsItWithinFiveSeconds) {
  TempDir dir;
  write_text(
      dir / "cfg.toml",
      watch_config(dir.path(), "mode = \"tsai-shah\"\nsfs_iterations = 100000\nworkers = 1\n"));
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  ASSERT_TRUE(wait_until([&] { return fs::exists(dir / "spool" / "status.json"); }, 10s))
      << daemon.log();
  drop_into(dir / "inbox", "slow.png", 1, 640);
  const fs::path status = dir / "spool" / "status.json";
  ASSERT_TRUE(wait_until(
      [&] {
        const nlohmann::json s = read_json(status);
        return s.value("frames_in_flight", 0) == 1 && s.value("oldest_frame_seconds", 0.0) >= 1.0;
      },
      20s))
      << daemon.log();
  const std::string before = read_json(status)["updated_at"];
  std::this_thread::sleep_for(1200ms);
  const nlohmann::json during = read_json(status);
  EXPECT_NE(during["updated_at"], before) << "status.json froze during the frame";
  EXPECT_EQ(during["frames_in_flight"], 1);
  EXPECT_EQ(during["workers"], 1);
  const auto sent = std::chrono::steady_clock::now();
  daemon.signal(SIGTERM);
  const std::optional<int> code = daemon.wait(5s);
  ASSERT_TRUE(code) << "still running 5 s after SIGTERM during a long frame";
  EXPECT_EQ(*code, 0) << daemon.log();
  EXPECT_LT(std::chrono::steady_clock::now() - sent, 5s);
  EXPECT_EQ(names(dir / "spool" / "processing"), std::vector<std::string>{"slow.png"});
  EXPECT_TRUE(names(dir / "spool" / "attempts").empty()) << "the abandoned frame counted";
  EXPECT_TRUE(names(dir / "spool" / "out").empty());
  EXPECT_EQ(read_json(status)["state"], "stopped");
  EXPECT_NE(daemon.log().find("abandoned"), std::string::npos) << daemon.log();
}

// Two workers finish frames out of order now and then; records still appear in capture order.
TEST(Lifecycle, TwoWorkersPublishInCaptureOrder) {
  TempDir dir;
  fs::create_directory(dir / "frames");
  for (int i = 0; i < 12; ++i) {
    // Alternating sizes, so that neighbours take different times.
    write_disc(dir / "frames" / ("f" + std::string(i < 10 ? "0" : "") + std::to_string(i) + ".png"),
               i, i % 2 ? 160 : 480);
  }
  write_text(dir / "cfg.toml", "[source]\nkind = \"replay\"\npath = \"" +
                                   (dir / "frames").string() + "\"\nfps = 0\n" +
                                   "[pipeline]\nworkers = 2\n[output]\nspool = \"" +
                                   (dir / "spool").string() + "\"\n");
  DaemonProcess daemon(dir / "cfg.toml", dir / "log");
  const std::optional<int> code = daemon.wait(60s);
  ASSERT_TRUE(code) << daemon.log();
  EXPECT_EQ(*code, 0) << daemon.log();
  const std::string log = daemon.log();
  std::vector<std::string> order;
  const std::regex published(R"(published \S+ \((f\d\d\.png)\))");
  for (std::sregex_iterator it(log.begin(), log.end(), published), end; it != end; ++it)
    order.push_back((*it)[1]);
  ASSERT_EQ(order.size(), 12u) << log;
  EXPECT_TRUE(std::is_sorted(order.begin(), order.end())) << log;
  const nlohmann::json status = read_json(dir / "spool" / "status.json");
  EXPECT_EQ(status["workers"], 2);
  EXPECT_EQ(status["frames_published"], 12);
}

}  // namespace
}  // namespace shadescan::test
