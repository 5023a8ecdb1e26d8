// libcamera finds and drives the fake through its own enumeration: Debian's `cam`
// (libcamera-tools) lists the fake camera and captures frames from it through libcamera's
// uvcvideo pipeline handler, whose buffers are dma-bufs exported by VIDIOC_EXPBUF and imported
// back as V4L2_MEMORY_DMABUF.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

struct CamRun {
  int status = -1;
  std::string output;
};

// Runs cam under the fake (timeout guards against a hang), capturing stdout and stderr. Each
// test has its own device path: the fake's media node lock is shared by every process of one
// path, as a real camera's is, and tests run in parallel.
CamRun cam(const fs::path& work, const std::string& env, const std::string& args) {
  const fs::path log = work / "cam.txt";
  const std::string device = std::string{"/dev/video-cam-"} +
                             ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string command = "env LD_PRELOAD=" FAKEV4L2_LIBRARY " FAKEV4L2_DEVICE=" + device +
                              " " + env + " timeout 60 cam " + args + " > " + log.string() +
                              " 2>&1";
  CamRun run;
  const int rc = std::system(command.c_str());
  run.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  run.output = text.str();
  return run;
}

struct Frame {
  unsigned long sequence;
  unsigned long bytes;
};

// cam's line per completed request: "... cam0-stream0 seq: 000003 bytesused: 614400".
std::vector<Frame> frames(const std::string& output) {
  static const std::regex line(R"(cam0-stream0 seq: (\d+) bytesused: (\d+))");
  std::vector<Frame> found;
  for (auto it = std::sregex_iterator(output.begin(), output.end(), line);
       it != std::sregex_iterator(); ++it) {
    found.push_back({std::stoul((*it)[1]), std::stoul((*it)[2])});
  }
  return found;
}

std::vector<unsigned char> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The camera id libcamera's uvcvideo handler builds from the fake's sysfs: the USB port's ACPI
// path, the port and interface, vendor:product.
constexpr char kCameraId[] = R"(\_SB_.PCI0.XHC_.RHUB.HS09-1:1.0-1d6b:fa4e)";

class Cam : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v cam > /dev/null") != 0) GTEST_SKIP() << "no cam";
  }
  shadescan::test::TempDir work;
};

TEST_F(Cam, ListsTheFakeCamera) {
  const CamRun run = cam(work.path(), "", "--list");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find(std::string("1: 'Fake UVC Camera' (") + kCameraId + ")"),
            std::string::npos)
      << run.output;
  EXPECT_EQ(run.output.find("2: "), std::string::npos) << "one camera only\n" << run.output;
}

TEST_F(Cam, ListsTheFormatsAndSizesOfTheCamera) {
  const CamRun run = cam(work.path(), "", "-c 1 --list-properties --list-controls -I");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("Model = Fake UVC Camera"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("Location = 2"), std::string::npos) << run.output;  // external
  EXPECT_NE(run.output.find("PixelArraySize = 1280x720"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("Pixelformat: YUYV (320x240)-(1280x720)/(+0,+0)"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("Pixelformat: MJPEG (320x240)-(1280x720)/(+0,+0)"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("- 640x480"), std::string::npos) << run.output;
}

// The acceptance command: the default configuration (the largest MJPEG size).
TEST_F(Cam, CapturesTenFrames) {
  const CamRun run = cam(work.path(), "", "-c 1 --capture=10");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("configuring streams: (0) 1280x720-MJPEG"), std::string::npos)
      << run.output;
  const std::vector<Frame> got = frames(run.output);
  ASSERT_EQ(got.size(), 10u) << run.output;
  EXPECT_EQ(got[0].sequence, 0u) << run.output;
  for (std::size_t i = 0; i < got.size(); ++i) {
    // Increasing: a frame the application was late for is skipped, never repeated.
    if (i > 0) {
      EXPECT_GT(got[i].sequence, got[i - 1].sequence) << run.output;
    }
    // A compressed frame: smaller than the 1280x720 YUYV buffer, bigger than a header.
    EXPECT_GT(got[i].bytes, 1000u) << run.output;
    EXPECT_LT(got[i].bytes, 1280u * 720 * 2) << run.output;
  }
}

TEST_F(Cam, CapturesYuyvFramesOfTheFullSize) {
  const CamRun run =
      cam(work.path(), "", "-c 1 --capture=10 -s pixelformat=YUYV,width=640,height=480");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("configuring streams: (0) 640x480-YUYV"), std::string::npos)
      << run.output;
  const std::vector<Frame> got = frames(run.output);
  ASSERT_EQ(got.size(), 10u) << run.output;
  EXPECT_EQ(got[0].sequence, 0u) << run.output;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(got[i].sequence, got[i - 1].sequence) << run.output;
    }
    EXPECT_EQ(got[i].bytes, 640u * 480 * 2) << run.output;
  }
}

// cam writes what it maps of each dma-buf: the fake's frames land in the imported buffers.
TEST_F(Cam, FramesLandInTheImportedBuffers) {
  const fs::path pattern = work / "frame-#.bin";
  const CamRun run =
      cam(work.path(), "",
          "-c 1 --capture=3 -s pixelformat=YUYV,width=640,height=480 --file=" + pattern.string());
  ASSERT_EQ(run.status, 0) << run.output;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(work.path())) {
    if (entry.path().extension() == ".bin") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 3u) << run.output;
  const std::size_t frame = 640 * 480 * 2;
  const auto first = read_bytes(files[0]);
  const auto second = read_bytes(files[1]);
  ASSERT_EQ(first.size(), frame);
  ASSERT_EQ(second.size(), frame);
  // The generated pattern (no FAKEV4L2_FRAMES) is a disc that moves from frame to frame.
  const auto [low, high] = std::minmax_element(first.begin(), first.end());
  EXPECT_GT(*high - *low, 100);
  EXPECT_NE(first, second);
}

TEST_F(Cam, MjpegFramesAreWholeJpegs) {
  const fs::path pattern = work / "frame-#.jpg";
  const CamRun run =
      cam(work.path(), "",
          "-c 1 --capture=2 -s pixelformat=MJPEG,width=320,height=240 --file=" + pattern.string());
  ASSERT_EQ(run.status, 0) << run.output;
  const std::vector<Frame> got = frames(run.output);
  ASSERT_EQ(got.size(), 2u) << run.output;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(work.path())) {
    if (entry.path().extension() == ".jpg") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 2u) << run.output;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const auto bytes = read_bytes(files[i]);
    ASSERT_EQ(bytes.size(), got[i].bytes);  // cam writes bytesused bytes of the buffer
    EXPECT_EQ(bytes[0], 0xFF);
    EXPECT_EQ(bytes[1], 0xD8);
    EXPECT_EQ(bytes[bytes.size() - 2], 0xFF);
    EXPECT_EQ(bytes[bytes.size() - 1], 0xD9);
  }
}

// Without FAKEV4L2_DEVICE the fake is inert: libcamera finds no camera on this machine's
// (camera-less) sysfs.
TEST_F(Cam, WithoutTheFakeThereIsNoCamera) {
  const fs::path log = work / "plain.txt";
  const std::string command = "env -u FAKEV4L2_DEVICE LD_PRELOAD=" FAKEV4L2_LIBRARY
                              " timeout 60 cam --list > " +
                              log.string() + " 2>&1";
  std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str().find("Fake UVC Camera"), std::string::npos) << text.str();
}

}  // namespace
