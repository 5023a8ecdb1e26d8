// main() of the test programs that talk to the fake in-process: it makes sure libfakev4l2.so is
// preloaded by re-executing the program with LD_PRELOAD when it is not. (ctest's ENVIRONMENT
// property cannot be relied on for this: gtest_discover_tests keeps only the first entry of a
// list.) SHADESCAN_BINARY_DIR gets the build tree's value when the environment lacks it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace {

bool fake_mapped() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find("libfakev4l2.so") != std::string::npos) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (!fake_mapped() && std::getenv("FAKEV4L2_REEXECUTED") == nullptr) {
    std::string preload = FAKEV4L2_LIBRARY;
    if (const char* other = std::getenv("LD_PRELOAD"); other != nullptr && *other != '\0') {
      preload += std::string{":"} + other;
    }
    setenv("LD_PRELOAD", preload.c_str(), 1);
    setenv("FAKEV4L2_REEXECUTED", "1", 1);  // never loop if the preload cannot load
    execv("/proc/self/exe", argv);
  }
  setenv("SHADESCAN_BINARY_DIR", SHADESCAN_BUILD_DIR, 0);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
