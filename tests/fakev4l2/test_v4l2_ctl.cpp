// The fake is faithful enough for the real v4l2-ctl (v4l-utils): it lists the formats and
// streams frames through mmap, both directly and through libv4l2 (-w); and the kernel's own
// conformance suite, v4l2-compliance, finds no failure in it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int status = -1;
  std::string output;
};

// Runs a v4l-utils tool under the fake (timeout guards against a hang), capturing stdout and
// stderr.
ToolRun v4l_tool(const std::string& tool, const fs::path& work, const std::string& env,
                 const std::string& args) {
  const fs::path log = work / "out.txt";
  const std::string command =
      "env LD_PRELOAD=" FAKEV4L2_LIBRARY " FAKEV4L2_DEVICE=/dev/video-fake0 " + env +
      " timeout 60 " + tool + " -d /dev/video-fake0 " + args + " > " + log.string() + " 2>&1";
  ToolRun run;
  const int rc = std::system(command.c_str());
  run.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  run.output = text.str();
  return run;
}

ToolRun v4l2_ctl(const fs::path& work, const std::string& env, const std::string& args) {
  return v4l_tool("v4l2-ctl", work, env, args);
}

std::vector<unsigned char> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class V4l2Ctl : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v v4l2-ctl > /dev/null") != 0) GTEST_SKIP() << "no v4l2-ctl";
  }
  shadescan::test::TempDir work;  // removed with what v4l2-ctl wrote when the test ends
};

TEST_F(V4l2Ctl, ListsFormatsSizesAndRates) {
  const ToolRun run = v4l2_ctl(work.path(), "", "--list-formats-ext");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("'YUYV' (YUYV 4:2:2)"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("'MJPG' (Motion-JPEG, compressed)"), std::string::npos);
  EXPECT_NE(run.output.find("Size: Discrete 640x480"), std::string::npos);
  EXPECT_NE(run.output.find("Size: Discrete 1280x720"), std::string::npos);
  EXPECT_NE(run.output.find("(30.000 fps)"), std::string::npos);
}

TEST_F(V4l2Ctl, ReportsDriverAndCapabilities) {
  const ToolRun run = v4l2_ctl(work.path(), "", "--info");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("Driver name      : fakev4l2"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("Video Capture"), std::string::npos);
  EXPECT_NE(run.output.find("Streaming"), std::string::npos);
}

TEST_F(V4l2Ctl, StreamsTwentyYuyvFramesThroughMmap) {
  const fs::path out = work / "yuyv.raw";
  const ToolRun run =
      v4l2_ctl(work.path(), "", "--stream-mmap --stream-count=20 --stream-to=" + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  const std::size_t frame = 640 * 480 * 2;
  EXPECT_EQ(fs::file_size(out), 20 * frame);
  // The generated pattern (no FAKEV4L2_FRAMES) is a disc that moves from frame to frame.
  const auto bytes = read_bytes(out);
  const auto [low, high] = std::minmax_element(bytes.begin(), bytes.begin() + frame);
  EXPECT_GT(*high - *low, 100);
  EXPECT_FALSE(std::equal(bytes.begin(), bytes.begin() + frame, bytes.begin() + frame));
}

TEST_F(V4l2Ctl, StreamsMjpegAtAChosenSizeWithPoll) {
  const fs::path out = work / "mjpeg.raw";
  const ToolRun run = v4l2_ctl(work.path(), "",
                               "--set-fmt-video=width=320,height=240,pixelformat=MJPG "
                               "--stream-mmap --stream-poll --stream-count=5 --stream-to=" +
                                   out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  const auto bytes = read_bytes(out);
  ASSERT_GT(bytes.size(), 100u);
  EXPECT_EQ(bytes[0], 0xFF);
  EXPECT_EQ(bytes[1], 0xD8);
  EXPECT_EQ(bytes[bytes.size() - 2], 0xFF);
  EXPECT_EQ(bytes[bytes.size() - 1], 0xD9);
}

TEST_F(V4l2Ctl, StreamsThroughLibv4l2Wrapper) {
  // -w makes v4l2-ctl use libv4l2, which issues raw syscall(SYS_ioctl, ...) calls.
  const fs::path out = work / "wrapped.raw";
  const ToolRun run =
      v4l2_ctl(work.path(), "", "-w --stream-mmap --stream-count=5 --stream-to=" + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(fs::file_size(out), 5u * 640 * 480 * 2);
}

TEST_F(V4l2Ctl, UnplugEndsTheStreamWithoutAHang) {
  const fs::path out = work / "unplug.raw";
  const ToolRun run = v4l2_ctl(work.path(), "FAKEV4L2_UNPLUG_AFTER=5",
                               "--stream-mmap --stream-count=20 --stream-to=" + out.string());
  EXPECT_NE(run.status, 124) << "v4l2-ctl hung (killed by timeout)";
  EXPECT_EQ(fs::file_size(out), 5u * 640 * 480 * 2);
  // v4l2-ctl stops at the failed re-queue of the 5th buffer (ENODEV) and says so.
  EXPECT_NE(run.output.find("qbuf error"), std::string::npos) << run.output;
}

// Every test of the suite, streaming (-s: 60 frames each through MMAP with no poll, select and
// epoll) included, passes; the header of fakev4l2.cpp names what the fake leaves out.
TEST_F(V4l2Ctl, TheKernelsConformanceSuiteFindsNoFailure) {
  if (std::system("command -v v4l2-compliance > /dev/null") != 0)
    GTEST_SKIP() << "no v4l2-compliance";
  const ToolRun run = v4l_tool("v4l2-compliance", work.path(), "", "-s");
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("Failed: 0"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("test MMAP (epoll): OK"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("test blocking wait: OK"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("test VIDIOC_G/S_PRIORITY: OK"), std::string::npos) << run.output;
}

}  // namespace
