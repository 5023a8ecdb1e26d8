#include "base/frame_memory.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>

namespace shadescan {

void keep_frame_memory() {
  // Larger than any frame buffer (a 50 MP BGR image is 150 MB): served from the heap, not mmap.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  // Keep up to this much free memory at the top of the heap instead of trimming it after a frame.
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

void reserve_frame_memory(std::size_t bytes) {
  keep_frame_memory();
  // A fresh process faults in every page of its first frame: measured on the 2-core build
  // machine (a virtual machine, ~25 us a fault), the contour stage of a cold `reconstruct` of a
  // 640x480 JPEG took 17 ms instead of its 0.6 ms, and 3 ms with huge pages.
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  void* block = std::malloc(bytes);
  if (block == nullptr) return;
  const auto from = (reinterpret_cast<std::uintptr_t>(block) + huge - 1) & ~(huge - 1);
  const auto to = (reinterpret_cast<std::uintptr_t>(block) + bytes) & ~(huge - 1);
  // Failure (no THP in the kernel, THP switched off) leaves ordinary pages: nothing to report.
  if (to > from) (void)::madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE);
  // Back to the top of the heap, which keep_frame_memory keeps: the frame's buffers come from it.
  std::free(block);
}

}  // namespace shadescan
