// The real shadescand under the fake camera (issue 4, "Tests that run the real daemon"). The
// fake is preloaded into this test process, and the daemon inherits LD_PRELOAD and the script.
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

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

class DaemonV4l2 : public test::DaemonUnderFake {
 protected:
  std::string v4l2_source(const std::string& extra) const {
    return "kind = \"v4l2\"\ndevice = \"" + device + "\"\nwidth = 320\nheight = 240\n" + extra;
  }
};

TEST_F(DaemonV4l2, YuyvModelsArePublishedAtTheCameraRate) {
  FakeScript script({{"FAKEV4L2_DEVICE", device}});
  Daemon daemon(work, v4l2_source("format = \"yuyv\"\nfps = 10\n"));
  ASSERT_TRUE(eventually([&] { return daemon.records() >= 10; }, 20s))
      << "records: " << daemon.records() << " status: " << daemon.status().dump();
  EXPECT_EQ(daemon.text("source_state"), "streaming");
  const auto [code, took] = daemon.terminate();
  EXPECT_EQ(code, 0);
  EXPECT_EQ(daemon.counter("reconnects"), 0u);
  for (const auto& entry : fs::directory_iterator(work / "spool" / "out")) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    const auto record = nlohmann::json::parse(in, nullptr, false);
    EXPECT_EQ(record.value("input", ""), device) << record.dump();
    break;
  }
}

TEST_F(DaemonV4l2, MjpegIsNegotiatedAndDecoded) {
  FakeScript script({{"FAKEV4L2_DEVICE", device}});
  Daemon daemon(work, v4l2_source("format = \"mjpeg\"\nfps = 10\n"));
  ASSERT_TRUE(eventually([&] { return daemon.records() >= 3; }, 20s)) << daemon.status().dump();
  EXPECT_EQ(daemon.counter("frames_failed"), 0u);
  EXPECT_EQ(daemon.terminate().first, 0);
}

TEST_F(DaemonV4l2, UnplugAndReplugAreRecovered) {
  FakeScript script({{"FAKEV4L2_DEVICE", device},
                     {"FAKEV4L2_UNPLUG_AFTER", "10"},
                     {"FAKEV4L2_REPLUG_AFTER_MS", "500"}});
  Daemon daemon(work, v4l2_source("fps = 30\n"));
  ASSERT_TRUE(eventually([&] { return daemon.counter("reconnects") >= 1; }, 15s))
      << daemon.status().dump();
  const int before = daemon.records();
  ASSERT_TRUE(eventually([&] { return daemon.records() > before; }, 10s))
      << "no model after the reconnect: " << daemon.status().dump();
  EXPECT_TRUE(daemon.running());
  EXPECT_EQ(daemon.terminate().first, 0);
}

TEST_F(DaemonV4l2, HundredUnplugCyclesLeaveFdsAndMemoryFlat) {
  FakeScript script({{"FAKEV4L2_DEVICE", device},
                     {"FAKEV4L2_UNPLUG_AFTER", "1"},
                     {"FAKEV4L2_REPLUG_AFTER_MS", "1"}});
  Daemon daemon(work, v4l2_source("fps = 60\n"));
  // Minimums over a window: a publish briefly holds extra files, a leak raises the floor.
  int fds_early = 1 << 20, fds_late = 1 << 20;
  long rss_early = 0;
  ASSERT_TRUE(eventually(
      [&] {
        const auto reconnects = daemon.counter("reconnects");
        if (reconnects >= 5 && reconnects <= 15) {
          fds_early = std::min(fds_early, daemon.open_fds());
          if (rss_early == 0) rss_early = daemon.rss_kib();
        }
        if (reconnects >= 60) fds_late = std::min(fds_late, daemon.open_fds());
        return reconnects >= 100;
      },
      60s))
      << daemon.status().dump();
  const long rss_late = daemon.rss_kib();
  std::printf("daemon fds: min early %d, min late %d; RSS early %ld KiB, late %ld KiB\n", fds_early,
              fds_late, rss_early, rss_late);
  EXPECT_LT(fds_early, 1 << 20);
  EXPECT_LE(fds_late, fds_early);
#ifndef SHADESCAN_SANITIZED  // ASan keeps freed memory in quarantine: RSS says nothing there
  EXPECT_LT(rss_late - rss_early, 8192);
#endif
  EXPECT_EQ(daemon.terminate().first, 0);
}

TEST_F(DaemonV4l2, BrokenFramesAreDroppedAndCountedNeverFatal) {
  FakeScript script({{"FAKEV4L2_DEVICE", device},
                     {"FAKEV4L2_CORRUPT_MJPEG", "1"},
                     {"FAKEV4L2_SHORT_FRAMES", "1"}});
  Daemon daemon(work, v4l2_source("format = \"mjpeg\"\nfps = 30\n"));
  ASSERT_TRUE(eventually(
      [&] { return daemon.records() >= 3 && daemon.counter("frames_dropped") >= 3; }, 20s))
      << daemon.status().dump();
  EXPECT_EQ(daemon.counter("reconnects"), 0u);
  EXPECT_EQ(daemon.terminate().first, 0);
}

TEST_F(DaemonV4l2, SigtermDuringAStallExitsWithinFiveSeconds) {
  FakeScript script({{"FAKEV4L2_DEVICE", device}, {"FAKEV4L2_STALL_AFTER", "3"}});
  // A long device timeout keeps the source inside the stall instead of reconnecting.
  Daemon daemon(work, v4l2_source("fps = 30\ntimeout_ms = 60000\n"));
  ASSERT_TRUE(eventually([&] { return daemon.counter("frames_captured") >= 3; }, 20s))
      << daemon.status().dump();
  std::this_thread::sleep_for(500ms);  // well inside the stall now
  const auto [code, took] = daemon.terminate();
  std::printf("exit after SIGTERM during a stall: %lld ms\n", static_cast<long long>(took.count()));
  EXPECT_EQ(code, 0);
  EXPECT_LT(took, 5s);
}

TEST_F(DaemonV4l2, LibcameraWithoutCameraWaitsAndStopsCleanly) {
  Daemon daemon(work, "kind = \"libcamera\"\n");
  ASSERT_TRUE(eventually([&] { return daemon.text("source_state") == "waiting"; }, 20s))
      << daemon.status().dump();
  EXPECT_NE(daemon.text("last_error").find("waiting for camera any"), std::string::npos)
      << daemon.text("last_error");
  const auto [code, took] = daemon.terminate();
  EXPECT_EQ(code, 0);
  EXPECT_LT(took, 5s);
}

}  // namespace
}  // namespace shadescan
