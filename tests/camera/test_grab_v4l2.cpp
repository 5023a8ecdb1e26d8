// `shadescan grab` as an operator runs it, for the reference frame of the empty backdrop: from
// the fake camera (preloaded into this process, the CLI inherits it) through the real V4L2 code,
// from a replay configuration, and the clear errors when there is nothing to grab.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "fake_camera.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;

struct GrabRun {
  int status = -1;
  std::string output;
};

class Grab : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* dir = std::getenv("SHADESCAN_BINARY_DIR");
    if (dir == nullptr || !fs::exists(fs::path(dir) / "cli" / "shadescan"))
      GTEST_SKIP() << "the shadescan CLI is not built";
    cli = fs::path(dir) / "cli" / "shadescan";
    work = fs::temp_directory_path() /
           ("shadescan-grab-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(work);
  }
  void TearDown() override { fs::remove_all(work); }

  GrabRun grab(const std::string& args) const {
    const fs::path log = work / "log.txt";
    const int rc = std::system(
        ("timeout 60 " + cli.string() + " grab " + args + " > " + log.string() + " 2>&1").c_str());
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, text.str()};
  }

  fs::path cli;
  fs::path work;
};

TEST_F(Grab, OneFrameOfTheFakeCameraAfterItsExposureSettles) {
  const std::string device = test::device_for_test();
  const test::TempDir frames;
  test::make_frames(frames.path(), cv::Scalar(40, 120, 200));
  test::FakeScript script(
      {{"FAKEV4L2_DEVICE", device}, {"FAKEV4L2_FRAMES", frames.path().string()}});
  const fs::path out = work / "backdrop.png";
  const GrabRun run = grab("--device " + device + " -o " + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  const cv::Mat frame = cv::imread(out.string());
  ASSERT_EQ(frame.size(), cv::Size(640, 480));
  // The fake's picture, through YUYV: the colour within the conversion's rounding.
  const cv::Scalar mean = cv::mean(frame);
  EXPECT_NEAR(mean[0], 40, 6);
  EXPECT_NEAR(mean[1], 120, 6);
  EXPECT_NEAR(mean[2], 200, 6);
  EXPECT_NE(run.output.find("640x480 from " + device), std::string::npos) << run.output;
}

TEST_F(Grab, TheFirstFrameOfAReplayConfiguration) {
  const test::TempDir frames;
  test::make_frames(frames.path(), cv::Scalar(10, 20, 30), 2);
  const fs::path config = work / "shadescan.toml";
  // Its background is missing: grab is how it is made, so it must not need it.
  std::ofstream(config) << "[source]\nkind = \"replay\"\npath = \"" << frames.path().string()
                        << "\"\n[pipeline]\nbackground = \"" << (work / "none.png").string()
                        << "\"\n";
  const fs::path out = work / "first.png";
  const GrabRun run = grab("--config " + config.string() + " -o " + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(cv::imread(out.string()).at<cv::Vec3b>(5, 5), cv::Vec3b(10, 20, 30));
}

TEST_F(Grab, NothingToGrabIsAClearErrorAndNoFile) {
  const fs::path out = work / "none.png";
  GrabRun run = grab("--device /dev/video-none-at-all --timeout-ms 300 -o " + out.string());
  EXPECT_EQ(run.status, 6) << run.output;
  EXPECT_NE(run.output.find("no frame within 300 ms"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("/dev/video-none-at-all"), std::string::npos) << run.output;
  const fs::path watch = work / "watch.toml";
  std::ofstream(watch) << "[source]\nkind = \"watch\"\n";
  run = grab("--config " + watch.string() + " -o " + out.string());
  EXPECT_EQ(run.status, 2) << run.output;
  EXPECT_EQ(grab("--config " + (work / "missing.toml").string() + " -o " + out.string()).status, 2);
  EXPECT_EQ(grab("--device /dev/video0 -o " + (work / "x.jpg").string()).status, 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace shadescan
