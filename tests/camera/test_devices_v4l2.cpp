// `shadescan devices` lists the fake camera with its formats and sizes, as a V4L2 node and as a
// libcamera camera, and says clearly when there is no camera. The fake is preloaded into this
// process and the CLI inherits it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fake_camera.hpp"

namespace shadescan {
namespace {

namespace fs = std::filesystem;

struct Listing {
  int status = -1;
  std::string output;
};

Listing run_devices() {
  const char* dir = std::getenv("SHADESCAN_BINARY_DIR");
  const fs::path cli = fs::path(dir == nullptr ? "" : dir) / "cli" / "shadescan";
  const fs::path out =
      fs::temp_directory_path() / ("shadescan-devices-" + std::to_string(getpid()));
  const std::string command = "timeout 30 " + cli.string() + " devices > " + out.string() + " 2>&1";
  Listing listing;
  const int rc = std::system(command.c_str());
  listing.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  listing.output = text.str();
  fs::remove(out);
  return listing;
}

class DevicesCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* dir = std::getenv("SHADESCAN_BINARY_DIR");
    if (dir == nullptr || !fs::exists(fs::path(dir) / "cli" / "shadescan")) {
      GTEST_SKIP() << "the shadescan CLI is not built";
    }
  }
};

TEST_F(DevicesCommand, ListsTheFakeCameraWithFormatsAndSizes) {
  const std::string device = test::device_for_test();
  test::FakeScript script({{"FAKEV4L2_DEVICE", device}});
  const Listing listing = run_devices();
  ASSERT_EQ(listing.status, 0) << listing.output;
  EXPECT_NE(listing.output.find("  " + device + ": Fake UVC Camera (driver fakev4l2"),
            std::string::npos)
      << listing.output;
  EXPECT_NE(listing.output.find("YUYV (YUYV 4:2:2) 320x240 640x480 1280x720"), std::string::npos)
      << listing.output;
  EXPECT_NE(listing.output.find("MJPG (Motion-JPEG) 320x240 640x480 1280x720"), std::string::npos);
  EXPECT_NE(listing.output.find("libcamera cameras:"), std::string::npos);
}

// libcamera finds the same camera through its own enumeration (the fake's sysfs and media
// node) and lists what its uvcvideo pipeline handler offers.
TEST_F(DevicesCommand, ListsTheFakeCameraUnderLibcameraWithFormatsAndSizes) {
  test::FakeScript script({{"FAKEV4L2_DEVICE", test::device_for_test()}});
  const Listing listing = run_devices();
  ASSERT_EQ(listing.status, 0) << listing.output;
  const std::size_t section = listing.output.find("libcamera cameras:\n");
  ASSERT_NE(section, std::string::npos) << listing.output;
  const std::string libcamera = listing.output.substr(section);
  EXPECT_NE(libcamera.find("\n  \\_SB_.PCI0.XHC_.RHUB.HS09-1:1.0-1d6b:fa4e: Fake UVC Camera\n"),
            std::string::npos)
      << listing.output;
  EXPECT_NE(libcamera.find("\n    MJPEG 320x240 640x480 1280x720\n"), std::string::npos)
      << listing.output;
  EXPECT_NE(libcamera.find("\n    YUYV 320x240 640x480 1280x720\n"), std::string::npos)
      << listing.output;
  EXPECT_EQ(libcamera.find("none found"), std::string::npos) << listing.output;
}

TEST_F(DevicesCommand, SaysSoWhenThereIsNoCamera) {
  test::FakeScript script({});  // no FAKEV4L2_DEVICE: only the machine's own /dev/video*
  if (!test::v4l2_nodes_absent()) GTEST_SKIP() << "this machine has /dev/video* nodes";
  const Listing listing = run_devices();
  ASSERT_EQ(listing.status, 0) << listing.output;
  EXPECT_NE(listing.output.find("V4L2 capture devices:\n  none found"), std::string::npos)
      << listing.output;
  EXPECT_NE(listing.output.find("No camera found"), std::string::npos) << listing.output;
}

}  // namespace
}  // namespace shadescan
