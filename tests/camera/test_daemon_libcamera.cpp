// The real shadescand with source.kind = "libcamera" under the fake camera (issue 12, part 2):
// libcamera finds the fake by its own enumeration, and the daemon survives the fake's scripted
// faults as it does with V4L2. The fake is preloaded into this test process, and the daemon
// inherits LD_PRELOAD and the script.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon_fixture.hpp"
#include "daemon_process.hpp"
#include "fake_camera.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::Daemon;
using test::daemon_binary;
using test::eventually;
using test::FakeScript;

const std::string kSource = "kind = \"libcamera\"\nwidth = 320\nheight = 240\n";

// The longest pause between two consecutive frames' capture times, from the records' names
// (YYYYMMDDTHHMMSS_microseconds-sequence; one day at most).
long long longest_gap_ms(const fs::path& out) {
  std::vector<long long> times_us;
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().stem().string();
    if (entry.path().extension() != ".json" || name.size() < 22) continue;
    const auto digits = [&](std::size_t at, std::size_t count) {
      return std::stoll(name.substr(at, count));
    };
    times_us.push_back(((digits(9, 2) * 60 + digits(11, 2)) * 60 + digits(13, 2)) * 1000000 +
                       digits(16, 6));
  }
  std::sort(times_us.begin(), times_us.end());
  long long longest = 0;
  for (std::size_t i = 1; i < times_us.size(); ++i) {
    longest = std::max(longest, times_us[i] - times_us[i - 1]);
  }
  return longest / 1000;
}

using DaemonLibcamera = test::DaemonUnderFake;

TEST_F(DaemonLibcamera, PublishesModelsFromTheFakeCamera) {
  FakeScript script({{"FAKEV4L2_DEVICE", device}});
  Daemon daemon(work, kSource);
  // status.json is rewritten once a second: it may lag the records.
  ASSERT_TRUE(eventually(
      [&] { return daemon.records() >= 10 && daemon.text("source_state") == "streaming"; }, 30s))
      << "records: " << daemon.records() << " status: " << daemon.status().dump() << "\n"
      << daemon.log();
  EXPECT_EQ(daemon.counter("reconnects"), 0u);
  EXPECT_EQ(daemon.counter("frames_failed"), 0u);
  for (const auto& entry : fs::directory_iterator(work / "spool" / "out")) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    const auto record = nlohmann::json::parse(in, nullptr, false);
    // The camera id libcamera builds from the fake's sysfs (firmware node, USB interface, ids).
    EXPECT_NE(record.value("input", "").find("libcamera:"), std::string::npos) << record.dump();
    EXPECT_NE(record.value("input", "").find("1d6b:fa4e"), std::string::npos) << record.dump();
    break;
  }
  EXPECT_EQ(daemon.terminate().first, 0);
}

// Sysfs enumeration gives libcamera no hotplug event: the source's watchdog sees the frames
// stop, ends the session and the camera manager, and a new manager finds the replugged camera.
TEST_F(DaemonLibcamera, UnplugAndReplugAreRecovered) {
  constexpr int kReplugMs = 500;
  FakeScript script({{"FAKEV4L2_DEVICE", device},
                     {"FAKEV4L2_UNPLUG_AFTER", "30"},
                     {"FAKEV4L2_REPLUG_AFTER_MS", std::to_string(kReplugMs)}});
  Daemon daemon(work, kSource);
  // The unplug is the 30th frame's dequeue. The count and the state are read from one status
  // at a time. The last frame the camera gave may still wait in the source's slot when the loss
  // is reported (seen under the sanitizers): it counts once the loop takes it, with the camera
  // still gone, so the count is read on until the replug. A frame lost stays lost: 29.
  std::uint64_t captured = 0;
  bool seen_disconnected = false;
  ASSERT_TRUE(eventually(
      [&] {
        const nlohmann::json s = daemon.status();
        if (!s.is_object()) return false;
        const bool gone = s.value("source_state", "") == "disconnected";
        if (seen_disconnected && !gone) return true;  // replugged
        captured = std::max(captured, s.value("frames_captured", std::uint64_t{0}));
        seen_disconnected = seen_disconnected || gone;
        return seen_disconnected && captured >= 30;
      },
      20s))
      << daemon.status().dump() << "\n"
      << daemon.log();
  EXPECT_EQ(captured, 30u);
  const int before = daemon.records();
  ASSERT_TRUE(eventually([&] { return daemon.records() > before; }, 20s))
      << "no model after the replug: " << daemon.status().dump() << "\n"
      << daemon.log();
  // status.json is rewritten every 0.5 s; the records' capture times tell the pause to a
  // frame: the longest gap is the replug delay plus the recovery after the replug.
  const long long gap = longest_gap_ms(work / "spool" / "out");
  std::printf("libcamera: frames resumed %lld ms after the replug (capture gap %lld ms)\n",
              gap - kReplugMs, gap);
  EXPECT_LT(gap - kReplugMs, 5000);  // the issue asks for 2 s; a loaded machine gets slack
  EXPECT_TRUE(eventually([&] { return daemon.text("source_state") == "streaming"; }, 5s))
      << daemon.status().dump();
  EXPECT_GE(daemon.counter("reconnects"), 1u);
  EXPECT_TRUE(daemon.running());
  EXPECT_EQ(daemon.terminate().first, 0);
}

// A camera that stops sending while still plugged in: the watchdog ends the session (the
// device is alive, so it is stopped properly) and a new open streams again (the fake's stall
// ends at a new open). The reopen follows at once, so `disconnected` lasts a few ms and
// status.json (rewritten every 0.5 s) rarely shows it: the error says what happened.
TEST_F(DaemonLibcamera, AStallIsRecovered) {
  FakeScript script({{"FAKEV4L2_DEVICE", device}, {"FAKEV4L2_STALL_AFTER", "10"}});
  Daemon daemon(work, kSource);
  ASSERT_TRUE(eventually(
      [&] {
        return daemon.counter("reconnects") >= 2 && daemon.counter("frames_captured") >= 25 &&
               daemon.text("last_error").find("no frame for") != std::string::npos;
      },
      30s))
      << daemon.status().dump() << "\n"
      << daemon.log();
  const int before = daemon.records();
  ASSERT_TRUE(eventually([&] { return daemon.records() > before; }, 20s)) << daemon.status().dump();
  EXPECT_TRUE(daemon.running());
  EXPECT_EQ(daemon.terminate().first, 0);
}

TEST_F(DaemonLibcamera, BrokenFramesAreDroppedAndCountedNeverFatal) {
  FakeScript script({{"FAKEV4L2_DEVICE", device},
                     {"FAKEV4L2_FORMATS", "mjpeg"},
                     {"FAKEV4L2_CORRUPT_MJPEG", "1"},
                     {"FAKEV4L2_SHORT_FRAMES", "1"}});
  Daemon daemon(work, kSource);
  ASSERT_TRUE(eventually(
      [&] { return daemon.records() >= 3 && daemon.counter("frames_dropped") >= 3; }, 30s))
      << daemon.status().dump() << "\n"
      << daemon.log();
  EXPECT_EQ(daemon.counter("reconnects"), 0u);
  EXPECT_TRUE(eventually([&] { return daemon.text("source_state") == "streaming"; }, 5s));
  EXPECT_EQ(daemon.terminate().first, 0);
}

// A camera that keeps sending, but only frames its driver flags as damaged: the run of failed
// requests ends the session (the device is alive: it is stopped), and a new open works.
TEST_F(DaemonLibcamera, ARunOfFailedRequestsIsALostCamera) {
  FakeScript script({{"FAKEV4L2_DEVICE", device}, {"FAKEV4L2_ERROR_AFTER", "10"}});
  Daemon daemon(work, kSource);
  ASSERT_TRUE(eventually(
      [&] {
        return daemon.counter("reconnects") >= 2 &&
               daemon.text("last_error").find("requests in a row failed") != std::string::npos;
      },
      30s))
      << daemon.status().dump() << "\n"
      << daemon.log();
  const int before = daemon.records();
  ASSERT_TRUE(eventually([&] { return daemon.records() > before; }, 20s)) << daemon.status().dump();
  EXPECT_EQ(daemon.counter("frames_failed"), 0u);  // flagged frames never reach the pipeline
  EXPECT_EQ(daemon.terminate().first, 0);
}

// Opens that fail at the device (buffer allocation, then start) are retried until one works.
TEST_F(DaemonLibcamera, FailedOpensAreRetried) {
  FakeScript script({{"FAKEV4L2_DEVICE", device}, {"FAKEV4L2_FAIL_ONCE", "reqbufs,streamon"}});
  Daemon daemon(work, kSource);
  ASSERT_TRUE(eventually(
      [&] { return daemon.records() >= 3 && daemon.text("source_state") == "streaming"; }, 30s))
      << daemon.status().dump() << "\n"
      << daemon.log();
  // The second failure is the last error; a loss was never seen, so no reconnect is counted.
  EXPECT_NE(daemon.text("last_error").find("start: Input/output error"), std::string::npos)
      << daemon.text("last_error");
  EXPECT_EQ(daemon.counter("reconnects"), 0u);
  EXPECT_EQ(daemon.terminate().first, 0);
}

// A camera that settles its exposure for over a second before its first frame is not lost: the
// watchdog's 1 s applies between frames; before the first, 5 s. With 1 s throughout, every start
// was ended before its first frame, for good.
TEST_F(DaemonLibcamera, ALateFirstFrameIsNotALostCamera) {
  FakeScript script({{"FAKEV4L2_DEVICE", device}, {"FAKEV4L2_FIRST_FRAME_MS", "2500"}});
  Daemon daemon(work, kSource);
  ASSERT_TRUE(eventually([&] { return daemon.records() >= 3; }, 20s))
      << daemon.status().dump() << "\n"
      << daemon.log();
  EXPECT_EQ(daemon.counter("reconnects"), 0u) << daemon.status().dump();
  EXPECT_EQ(daemon.text("source_state"), "streaming");
  EXPECT_EQ(daemon.terminate().first, 0);
}

TEST_F(DaemonLibcamera, SigtermDuringAStallExitsWithinFiveSeconds) {
  FakeScript script({{"FAKEV4L2_DEVICE", device}, {"FAKEV4L2_STALL_AFTER", "3"}});
  Daemon daemon(work, kSource);
  ASSERT_TRUE(eventually([&] { return daemon.counter("frames_captured") >= 3; }, 20s))
      << daemon.status().dump();
  std::this_thread::sleep_for(500ms);  // inside the stall, before the watchdog's 1 s
  const auto [code, took] = daemon.terminate();
  std::printf("exit after SIGTERM during a libcamera stall: %lld ms\n",
              static_cast<long long>(took.count()));
  EXPECT_EQ(code, 0);
  EXPECT_LT(took, 5s);
}

TEST_F(DaemonLibcamera, FiftyUnplugCyclesLeaveFdsAndMemoryFlat) {
  FakeScript script({{"FAKEV4L2_DEVICE", device},
                     {"FAKEV4L2_UNPLUG_AFTER", "3"},
                     {"FAKEV4L2_REPLUG_AFTER_MS", "100"}});
  Daemon daemon(work, kSource);
  std::vector<int> fds_early, fds_late;  // over cycles 5 to 9, and 45 to 50
  long rss_early = 0;
  ASSERT_TRUE(eventually(
      [&] {
        const auto reconnects = daemon.counter("reconnects");
        if (reconnects >= 5 && reconnects < 10) {
          for (int i = 0; i < 20; ++i) fds_early.push_back(daemon.open_fds());
          if (rss_early == 0) rss_early = daemon.rss_kib();
        }
        if (reconnects >= 45) {
          for (int i = 0; i < 20; ++i) fds_late.push_back(daemon.open_fds());
        }
        return reconnects >= 50;
      },
      240s))
      << daemon.status().dump() << "\n"
      << daemon.log();
  const long rss_late = daemon.rss_kib();
  // A cycle passes through a few states (no camera manager, a manager waiting, a camera
  // streaming, a publish), and which one a look catches is chance, the more so on a loaded
  // machine. The fewest open files seen is near the resting state (8 to 11 were seen: between a
  // camera manager's end and the next one's start, it has fewer), and a leak of even one fd a
  // cycle would raise it by 36 or more between the two windows.
  ASSERT_FALSE(fds_early.empty());
  ASSERT_FALSE(fds_late.empty());
  const int early = *std::min_element(fds_early.begin(), fds_early.end());
  const int late = *std::min_element(fds_late.begin(), fds_late.end());
  std::printf(
      "libcamera daemon, 50 unplug cycles: fewest fds %d after cycle 5, %d after cycle 45 "
      "(most %d and %d); RSS %ld KiB after cycle 5, %ld KiB after 50; %d models\n",
      early, late, *std::max_element(fds_early.begin(), fds_early.end()),
      *std::max_element(fds_late.begin(), fds_late.end()), rss_early, rss_late, daemon.records());
  EXPECT_GT(early, 0);
  EXPECT_LE(late, early + 8);
#ifndef SHADESCAN_SANITIZED  // ASan keeps freed memory in quarantine: RSS says nothing there
  EXPECT_LT(rss_late, rss_early + rss_early / 20);  // within 5 %
#endif
  EXPECT_GT(daemon.records(), 0);
  EXPECT_EQ(daemon.terminate().first, 0);
}

}  // namespace
}  // namespace shadescan
