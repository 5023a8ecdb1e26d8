// reserve_frame_memory: a cold process's frame buffers come from heap asked to be huge pages.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "base/frame_memory.hpp"

namespace {

long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// "always [madvise] never": the kernel's transparent huge page mode, bracketed.
std::string huge_page_mode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(in, modes);
  const auto open = modes.find('['), close = modes.find(']');
  return open == std::string::npos || close < open ? "" : modes.substr(open + 1, close - open - 1);
}

// Runs in a death test's child: a failure ends it with a status the parent reports.
long faults_touching(std::size_t bytes) {
  const long before = minor_faults();
  auto* p = static_cast<unsigned char*>(std::malloc(bytes));
  if (p == nullptr) std::_Exit(2);
  std::memset(p, 1, bytes);
  // The pages must really be written: without this the compiler may drop the block altogether.
  asm volatile("" : : "r"(p) : "memory");
  if (p[0] + p[bytes / 2] + p[bytes - 1] != 3) std::_Exit(3);
  std::free(p);
  return minor_faults() - before;
}

}  // namespace

// Each measure runs in a process of its own, started afresh (the "threadsafe" death test style
// execs the test binary again): a reservation, once made, stays with the process.
constexpr std::size_t frame = std::size_t{32} << 20;

// 32 MB are 8,192 pages of 4 KB. With the reservation in huge pages: 16 faults for the 2 MB pages
// and up to 511 for the block's start before its first 2 MB boundary (measured: 281). The bound
// is a tenth of the pages.
TEST(FrameMemory, AReservedHeapIsFaultedInWithFarFewerFaultsThanPages) {
#ifdef SHADESCAN_SANITIZED
  GTEST_SKIP() << "a sanitizer's allocator replaces glibc's heap, which this is about";
#endif
  const std::string mode = huge_page_mode();
  if (mode != "madvise" && mode != "always") GTEST_SKIP() << "no transparent huge pages here";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        shadescan::reserve_frame_memory(2 * frame);
        const long first = faults_touching(frame);
        // Freed and taken again: the same pages, no new faults at all (keep_frame_memory's part).
        const long again = faults_touching(frame);
        std::fprintf(stderr, "faults %ld then %ld\n", first, again);
        std::_Exit(first < static_cast<long>(frame / 4096 / 10) && again < 16 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "faults");
}

// Without the reservation the same touch costs a fault a page: what the test above would see if
// reserve_frame_memory did nothing.
TEST(FrameMemory, WithoutTheReservationEveryPageIsAFault) {
#ifdef SHADESCAN_SANITIZED
  GTEST_SKIP() << "a sanitizer's allocator replaces glibc's heap, which this is about";
#endif
  if (huge_page_mode() == "always") GTEST_SKIP() << "every region gets huge pages here";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        shadescan::keep_frame_memory();
        const long faults = faults_touching(frame);
        std::fprintf(stderr, "faults %ld\n", faults);
        std::_Exit(faults > static_cast<long>(frame / 4096 / 2) ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "faults");
}
