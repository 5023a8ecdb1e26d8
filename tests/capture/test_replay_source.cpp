// The replay source: a directory in name order or a video, looped, each frame stamped.
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>
#include <thread>

#include "capture/replay_source.hpp"
#include "support.hpp"

namespace shadescan {
namespace {

using namespace std::chrono_literals;
using test::TempDir;

std::vector<Frame> drain(Source& source, int limit = 100) {
  std::vector<Frame> frames;
  for (int i = 0; i < limit && source.status().state != SourceState::finished; ++i) {
    if (std::optional<Frame> f = source.next(500ms)) frames.push_back(std::move(*f));
  }
  return frames;
}

TEST(ReplaySource, DirectoryInNameOrderLoopedThenFinished) {
  TempDir dir;
  for (const char* name : {"b.png", "a.png", "c.jpg"}) test::write_disc(dir / name, name[0]);
  test::write_text(dir / "notes.txt", "not a frame");
  test::write_disc(dir / ".hidden.png", 1);
  const auto source = make_replay_source({.path = dir.path(), .fps = 0, .loop = 2});
  EXPECT_FALSE(source->live());
  const std::vector<Frame> frames = drain(*source);
  ASSERT_EQ(frames.size(), 6u);
  const std::vector<std::string> order = {"a.png", "b.png", "c.jpg"};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].origin, order[i % 3]);
    EXPECT_EQ(frames[i].sequence, i);
    EXPECT_FALSE(frames[i].failure);
    EXPECT_EQ(frames[i].bgr.type(), CV_8UC3);
    EXPECT_EQ(frames[i].bgr.cols, 160);
    EXPECT_TRUE(frames[i].content_key.empty());  // a replay frame is a new capture each time
    if (i > 0) {
      EXPECT_GE(frames[i].captured_at, frames[i - 1].captured_at);
    }
  }
  EXPECT_EQ(source->status().state, SourceState::finished);
  EXPECT_FALSE(source->next(10ms));
}

TEST(ReplaySource, BrokenImageIsAFailedFrameNotAnException) {
  TempDir dir;
  test::write_disc(dir / "a.png", 1);
  test::write_text(dir / "b.png", "\x89PNG but not really");
  const auto source = make_replay_source({.path = dir.path(), .fps = 0, .loop = 1});
  const std::vector<Frame> frames = drain(*source);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_FALSE(frames[0].failure);
  ASSERT_TRUE(frames[1].failure);
  EXPECT_EQ(frames[1].failure->kind(), ErrorKind::bad_input);
  EXPECT_TRUE(frames[1].bgr.empty());
}

TEST(ReplaySource, FramesAboveMaxPixelsAreRefused) {
  TempDir dir;
  test::write_disc(dir / "a.png", 1, 200);
  const auto source = make_replay_source({.path = dir.path(), .fps = 0, .max_pixels = 100 * 100});
  const std::vector<Frame> frames = drain(*source);
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_TRUE(frames[0].failure);
  EXPECT_NE(std::string(frames[0].failure->what()).find("too large"), std::string::npos)
      << frames[0].failure->what();
}

TEST(ReplaySource, BadPathsAreConfigErrorsNamingTheKey) {
  TempDir dir;
  for (const std::filesystem::path& p : {dir / "missing", dir.path()}) {
    try {
      make_replay_source({.path = p});
      FAIL() << p;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::config);
      EXPECT_NE(std::string(e.what()).find("source.path"), std::string::npos) << e.what();
    }
  }
  test::write_text(dir / "clip.avi", "not a video");
  EXPECT_THROW(make_replay_source({.path = dir / "clip.avi"}), Error);
}

TEST(ReplaySource, VideoFileLooped) {
  TempDir dir;
  const std::filesystem::path video = dir / "clip.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(160, 160));
    if (!writer.isOpened()) GTEST_SKIP() << "OpenCV here cannot write MJPG/AVI";
    for (int i = 0; i < 4; ++i) writer.write(test::disc_image(i));
  }
  const auto source = make_replay_source({.path = video, .fps = 0, .loop = 2, .live = true});
  EXPECT_TRUE(source->live());
  const std::vector<Frame> frames = drain(*source);
  // Live: a frame the consumer was too slow for is superseded, never lost without a count. Two
  // loops of four frames are eight captures either way.
  const SourceStatus status = source->status();
  EXPECT_EQ(status.captured, 8u);
  EXPECT_EQ(frames.size() + status.dropped.superseded, 8u);
  ASSERT_GE(frames.size(), 2u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].origin, "clip.avi");
    if (i > 0) {
      EXPECT_GT(frames[i].sequence, frames[i - 1].sequence);
    }
    ASSERT_FALSE(frames[i].failure);
    EXPECT_EQ(frames[i].bgr.size(), cv::Size(160, 160));
  }
}

TEST(ReplaySource, PacedSourceReturnsNothingBeforeTheNextFrameIsDue) {
  TempDir dir;
  test::write_disc(dir / "a.png", 1);
  // One frame a minute: the first comes at once, the second not within a short wait.
  const auto source = make_replay_source({.path = dir.path(), .fps = 1.0 / 60, .loop = 0});
  EXPECT_TRUE(source->next(100ms));
  EXPECT_FALSE(source->next(50ms));
  EXPECT_EQ(source->status().state, SourceState::streaming);
}

TEST(ReplaySource, LiveReplayHandsOverTheNewestFrameAndNeverDecodesTheOthers) {
  TempDir dir;
  // Four damaged frames, then a good one: if any superseded frame were decoded, its failure
  // would show as a damaged drop or a last_error.
  for (const char* name : {"a.png", "b.png", "c.png", "d.png"})
    test::write_text(dir / name, "\x89PNG damaged");
  test::write_disc(dir / "e.png", 1);
  const auto source = make_replay_source({.path = dir.path(), .fps = 0, .loop = 1, .live = true});
  // The replay plays on its own clock, like a camera: wait until it has played everything.
  for (int i = 0; i < 2000 && source->status().captured < 5; ++i) std::this_thread::sleep_for(5ms);
  ASSERT_EQ(source->status().captured, 5u);
  const std::optional<Frame> frame = source->next(500ms);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->origin, "e.png");
  EXPECT_FALSE(frame->failure);
  EXPECT_EQ(frame->sequence, 0u);
  const SourceStatus status = source->status();
  EXPECT_EQ(status.dropped.superseded, 4u);
  EXPECT_EQ(status.dropped.damaged, 0u);
  EXPECT_TRUE(status.last_error.empty()) << status.last_error;
  EXPECT_FALSE(source->next(50ms));
  EXPECT_EQ(source->status().state, SourceState::finished);
}

TEST(ReplaySource, PacedReplayDeliversEveryFrameAndDropsNone) {
  TempDir dir;
  for (const char* name : {"a.png", "b.png", "c.png"}) test::write_disc(dir / name, name[0]);
  const auto source = make_replay_source({.path = dir.path(), .fps = 0, .loop = 3});
  EXPECT_EQ(drain(*source).size(), 9u);
  EXPECT_EQ(source->status().captured, 9u);
  EXPECT_EQ(source->status().dropped.total(), 0u);
}

}  // namespace
}  // namespace shadescan
