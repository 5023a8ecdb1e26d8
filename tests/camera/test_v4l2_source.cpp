// The V4L2 source against the fake UVC camera: negotiation, rate, faults and recovery.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "base/error.hpp"
#include "capture/camera/camera_sources.hpp"
#include "fake_camera.hpp"

namespace shadescan {
namespace {

using namespace std::chrono_literals;
using test::eventually;
using test::FakeScript;

class V4l2SourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::fake_preloaded()) GTEST_SKIP() << "libfakev4l2.so is not preloaded (run via ctest)";
    options.device = test::device_for_test();
    options.width = 320;
    options.height = 240;
    options.reconnect_min_ms = 20;
    options.reconnect_max_ms = 200;
  }

  // Takes up to `count` frames, giving up after `limit` without one.
  std::vector<Frame> take(Source& source, int count, std::chrono::milliseconds limit = 3s) {
    std::vector<Frame> frames;
    while (static_cast<int>(frames.size()) < count) {
      auto frame = source.next(limit);
      if (!frame) break;
      frames.push_back(std::move(*frame));
    }
    return frames;
  }

  V4l2Options options;
};

cv::Scalar mean_of(const Frame& frame) { return cv::mean(frame.bgr); }

TEST_F(V4l2SourceTest, YuyvIsNegotiatedAndKeepsColours) {
  const test::TempDir frames_dir;
  test::make_frames(frames_dir.path(), cv::Scalar(40, 120, 200));
  FakeScript script(
      {{"FAKEV4L2_DEVICE", options.device}, {"FAKEV4L2_FRAMES", frames_dir.path().string()}});
  options.format = "yuyv";
  options.width = 640;
  options.height = 480;
  auto source = make_v4l2_source(options);
  const auto frames = take(*source, 3);
  ASSERT_EQ(frames.size(), 3u) << source->status().last_error;
  EXPECT_EQ(frames[0].bgr.cols, 640);
  EXPECT_EQ(frames[0].bgr.rows, 480);
  EXPECT_EQ(frames[0].bgr.type(), CV_8UC3);
  EXPECT_EQ(frames[0].origin, options.device);
  EXPECT_EQ(frames[0].sequence, 0u);
  EXPECT_EQ(frames[2].sequence, 2u);
  const cv::Scalar mean = mean_of(frames[1]);
  EXPECT_NEAR(mean[0], 40, 4);
  EXPECT_NEAR(mean[1], 120, 4);
  EXPECT_NEAR(mean[2], 200, 4);
  EXPECT_EQ(source->status().state, SourceState::streaming);
}

TEST_F(V4l2SourceTest, MjpegWithoutHuffmanTablesIsDecoded) {
  // The fake strips DHT from its MJPEG frames, as UVC cameras do.
  const test::TempDir frames_dir;
  test::make_frames(frames_dir.path(), cv::Scalar(200, 60, 30));
  FakeScript script(
      {{"FAKEV4L2_DEVICE", options.device}, {"FAKEV4L2_FRAMES", frames_dir.path().string()}});
  options.format = "mjpeg";
  auto source = make_v4l2_source(options);
  const auto frames = take(*source, 3);
  ASSERT_EQ(frames.size(), 3u) << source->status().last_error;
  EXPECT_EQ(frames[0].bgr.cols, 320);
  EXPECT_EQ(frames[0].bgr.rows, 240);
  const cv::Scalar mean = mean_of(frames[2]);
  EXPECT_NEAR(mean[0], 200, 6);
  EXPECT_NEAR(mean[1], 60, 6);
  EXPECT_NEAR(mean[2], 30, 6);
  EXPECT_TRUE(source->status().last_error.empty()) << source->status().last_error;
}

TEST_F(V4l2SourceTest, DriverAdjustedSizeIsAccepted) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device}});
  options.width = 1000;  // the fake offers 320x240, 640x480, 1280x720
  options.height = 700;
  auto source = make_v4l2_source(options);
  const auto frames = take(*source, 1);
  ASSERT_EQ(frames.size(), 1u) << source->status().last_error;
  EXPECT_EQ(frames[0].bgr.cols, 1280);
  EXPECT_EQ(frames[0].bgr.rows, 720);
}

TEST_F(V4l2SourceTest, AutoFallsBackToGrey) {
  const test::TempDir frames_dir;
  test::make_frames(frames_dir.path(), cv::Scalar(10, 100, 250));
  FakeScript script({{"FAKEV4L2_DEVICE", options.device},
                     {"FAKEV4L2_FRAMES", frames_dir.path().string()},
                     {"FAKEV4L2_FORMATS", "grey"}});
  auto source = make_v4l2_source(options);
  const auto frames = take(*source, 2);
  ASSERT_EQ(frames.size(), 2u) << source->status().last_error;
  const cv::Scalar mean = mean_of(frames[1]);
  EXPECT_NEAR(mean[0], mean[1], 0.01);  // grey: B = G = R
  EXPECT_NEAR(mean[1], mean[2], 0.01);
  EXPECT_NEAR(mean[0], 0.114 * 10 + 0.587 * 100 + 0.299 * 250, 3);
}

TEST_F(V4l2SourceTest, MissingFormatIsReportedNotFatal) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device}});
  options.format = "grey";  // the fake offers YUYV and MJPEG only
  auto source = make_v4l2_source(options);
  ASSERT_TRUE(eventually([&] { return source->status().state == SourceState::waiting; }));
  EXPECT_NE(source->status().last_error.find("does not offer format grey"), std::string::npos)
      << source->status().last_error;
  EXPECT_FALSE(source->next(50ms).has_value());
}

TEST_F(V4l2SourceTest, MissingDeviceWaitsAndNextHonoursTimeout) {
  options.device = "/dev/video-does-not-exist";
  auto source = make_v4l2_source(options);
  ASSERT_TRUE(eventually([&] { return source->status().state == SourceState::waiting; }));
  EXPECT_NE(source->status().last_error.find("No such file or directory"), std::string::npos)
      << source->status().last_error;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(source->next(100ms).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);  // hang guard
}

TEST_F(V4l2SourceTest, OptionsThatCanNeverWorkAreConfigErrors) {
  const auto kind_of = [](V4l2Options o) {
    try {
      make_v4l2_source(o);
    } catch (const Error& e) {
      return e.kind();
    }
    return ErrorKind::usage;  // "did not throw"
  };
  V4l2Options bad = options;
  bad.format = "h264";
  EXPECT_EQ(kind_of(bad), ErrorKind::config);
  bad = options;
  bad.buffers = 0;
  EXPECT_EQ(kind_of(bad), ErrorKind::config);
  bad = options;
  bad.timeout_ms = 0;
  EXPECT_EQ(kind_of(bad), ErrorKind::config);
}

TEST_F(V4l2SourceTest, FramesArriveAtRoughlyTheDeviceRate) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device}});
  options.fps = 30;
  auto source = make_v4l2_source(options);
  ASSERT_TRUE(source->next(3s).has_value()) << source->status().last_error;
  // Counting frames over a second of a 30 fps camera (no timing is asserted, only a count).
  int frames = 0;
  const auto end = std::chrono::steady_clock::now() + 1s;
  while (std::chrono::steady_clock::now() < end) {
    if (source->next(200ms)) ++frames;
  }
  EXPECT_GE(frames, 15);
  EXPECT_LE(frames, 36);
}

TEST_F(V4l2SourceTest, SlowConsumerGetsNewestFrameAndDropsAreCounted) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device}});
  options.fps = 60;
  auto source = make_v4l2_source(options);
  ASSERT_TRUE(source->next(3s).has_value());
  std::this_thread::sleep_for(300ms);  // ~18 frames arrive meanwhile; one survives
  const auto frame = source->next(1s);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->sequence, 1u);
  EXPECT_GE(source->status().dropped.total(), 8u);
}

TEST_F(V4l2SourceTest, UnplugAndReplugAreRecovered) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device},
                     {"FAKEV4L2_UNPLUG_AFTER", "10"},
                     {"FAKEV4L2_REPLUG_AFTER_MS", "500"}});
  auto source = make_v4l2_source(options);
  int before = 0;
  bool saw_disconnected = false;
  for (int polls = 0; !saw_disconnected && polls < 100; ++polls) {
    if (source->next(100ms)) ++before;
    saw_disconnected = source->status().state == SourceState::disconnected;
  }
  ASSERT_TRUE(saw_disconnected) << "frames before: " << before;
  EXPECT_LE(before, 10);
  EXPECT_GE(before, 1);
  // ENODEV from the stream, or ENOENT from the first reopen attempt while unplugged.
  const std::string error = source->status().last_error;
  EXPECT_TRUE(error.find("No such device") != std::string::npos ||
              error.find("cannot open: No such file") != std::string::npos)
      << error;
  const auto lost = std::chrono::steady_clock::now();
  ASSERT_TRUE(eventually([&] { return source->status().reconnects >= 1; }, 5s));
  const auto recovered_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - lost);
  std::printf("recovered %lld ms after the unplug was seen\n",
              static_cast<long long>(recovered_ms.count()));
  EXPECT_EQ(source->status().reconnects, 1u);
  const auto frame = source->next(2s);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->sequence, static_cast<std::uint64_t>(before));  // sequence continues
}

TEST_F(V4l2SourceTest, HundredUnplugCyclesLeaveFdsAndMemoryFlat) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device},
                     {"FAKEV4L2_UNPLUG_AFTER", "1"},
                     {"FAKEV4L2_REPLUG_AFTER_MS", "1"}});
  options.fps = 60;
  options.reconnect_min_ms = 2;
  options.reconnect_max_ms = 5;
  const int fds_before = test::open_fd_count();
  long rss_at_10 = 0;
  int fds_max_early = 0;
  int fds_max_late = 0;
  {
    auto source = make_v4l2_source(options);
    std::uint64_t seen = 0;
    ASSERT_TRUE(eventually(
        [&] {
          source->next(1ms);
          const std::uint64_t reconnects = source->status().reconnects;
          if (reconnects != seen) {
            seen = reconnects;
            const int fds = test::open_fd_count();
            if (seen <= 10) fds_max_early = std::max(fds_max_early, fds);
            if (seen > 50) fds_max_late = std::max(fds_max_late, fds);
            if (seen == 10) rss_at_10 = test::rss_kib();
          }
          return seen >= 100;
        },
        60s))
        << "reconnects: " << source->status().reconnects;
    const long rss_at_100 = test::rss_kib();
    std::printf("fds before %d, max early %d, max late %d; RSS at 10 %ld KiB, at 100 %ld KiB\n",
                fds_before, fds_max_early, fds_max_late, rss_at_10, rss_at_100);
    EXPECT_LE(fds_max_late, fds_max_early);
#ifndef SHADESCAN_SANITIZED  // ASan keeps freed memory in quarantine: RSS says nothing there
    EXPECT_LT(rss_at_100 - rss_at_10, 4096);  // bounded: no per-cycle leak of buffers
#endif
  }
  EXPECT_EQ(test::open_fd_count(), fds_before);
}

TEST_F(V4l2SourceTest, StallIsDetectedTornDownAndRecovered) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device}, {"FAKEV4L2_STALL_AFTER", "5"}});
  options.timeout_ms = 300;
  auto source = make_v4l2_source(options);
  ASSERT_TRUE(source->next(3s).has_value());
  ASSERT_TRUE(eventually([&] {
    source->next(10ms);
    return source->status().state == SourceState::disconnected;
  }));
  EXPECT_NE(source->status().last_error.find("stalled"), std::string::npos)
      << source->status().last_error;
  ASSERT_TRUE(eventually([&] { return source->status().reconnects >= 1; }));
  EXPECT_TRUE(source->next(2s).has_value());  // the reopened camera delivers again
}

TEST_F(V4l2SourceTest, NextNeverBlocksLongerThanItsTimeoutDuringAStall) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device}, {"FAKEV4L2_STALL_AFTER", "2"}});
  options.timeout_ms = 5000;  // the device loop waits long; next() must not
  auto source = make_v4l2_source(options);
  ASSERT_TRUE(source->next(3s).has_value());
  source->next(200ms);  // the second frame, if any
  for (int i = 0; i < 3; ++i) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_FALSE(source->next(150ms).has_value());
    EXPECT_LT(std::chrono::steady_clock::now() - start, 1s);  // hang guard
  }
  EXPECT_EQ(source->status().state, SourceState::streaming);  // still inside the 5 s timeout
  const auto start = std::chrono::steady_clock::now();
  source.reset();  // destruction wakes the capture thread out of its poll
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
}

TEST_F(V4l2SourceTest, ShortFramesAreDroppedAndCounted) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device}, {"FAKEV4L2_SHORT_FRAMES", "1"}});
  options.format = "yuyv";
  auto source = make_v4l2_source(options);
  const auto frames = take(*source, 6);
  ASSERT_EQ(frames.size(), 6u);
  for (const Frame& frame : frames) EXPECT_EQ(frame.bgr.rows, 240);
  EXPECT_GE(source->status().dropped.total(), 5u);
  EXPECT_NE(source->status().last_error.find("short frame"), std::string::npos)
      << source->status().last_error;
  EXPECT_EQ(source->status().state, SourceState::streaming);
  EXPECT_EQ(source->status().reconnects, 0u);
}

TEST_F(V4l2SourceTest, CorruptMjpegIsDroppedAndCounted) {
  FakeScript script({{"FAKEV4L2_DEVICE", options.device}, {"FAKEV4L2_CORRUPT_MJPEG", "1"}});
  options.format = "mjpeg";
  auto source = make_v4l2_source(options);
  const auto frames = take(*source, 6);
  ASSERT_EQ(frames.size(), 6u);
  for (const Frame& frame : frames) EXPECT_FALSE(frame.bgr.empty());
  EXPECT_GE(source->status().dropped.total(), 5u);
  const std::string error = source->status().last_error;
  EXPECT_TRUE(error.find("SOI") != std::string::npos || error.find("EOI") != std::string::npos)
      << error;
  EXPECT_EQ(source->status().reconnects, 0u);
}

}  // namespace
}  // namespace shadescan
