#pragma once
// A test of the real shadescand against the preloaded fake camera: skipped when the daemon is not
// built or the fake not preloaded; each test its own device path (parallel tests never share a
// camera) and its own working folder, removed after.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "daemon_process.hpp"
#include "fake_camera.hpp"

namespace shadescan::test {

class DaemonUnderFake : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(daemon_binary()))
      GTEST_SKIP() << "shadescand not built: " << daemon_binary();
    if (!fake_preloaded()) GTEST_SKIP() << "libfakev4l2.so is not preloaded";
    device = device_for_test();
    work = std::filesystem::temp_directory_path() /
           ("shadescan-daemon-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { std::filesystem::remove_all(work); }

  std::string device;
  std::filesystem::path work;
};

}  // namespace shadescan::test
