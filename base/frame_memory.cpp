#include "base/frame_memory.hpp"

#include <malloc.h>

namespace shadescan {

void keep_frame_memory() {
  // Larger than any frame buffer (a 50 MP BGR image is 150 MB): served from the heap, not mmap.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  // Keep up to this much free memory at the top of the heap instead of trimming it after a frame.
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace shadescan
