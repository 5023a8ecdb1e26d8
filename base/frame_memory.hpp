#pragma once
// Per-frame buffers (grey image, Canny's gradients, masks: megabytes each) are freed and allocated
// again every frame. glibc hands blocks that large back to the kernel at once, so every frame
// pays for them again in page faults, which on a virtual machine cost more than the pipeline.
// Long-running processes (the daemon, the benchmark) call this once at start.

#include <cstddef>

namespace shadescan {

// Makes malloc keep freed frame-sized blocks for reuse: memory then stays at the peak of one
// frame instead of being returned and faulted in again.
void keep_frame_memory();

// For a process that works on one frame and exits (`shadescan reconstruct`): keep_frame_memory,
// then the heap grown by `bytes` at once, with transparent huge pages asked for there
// (MADV_HUGEPAGE), so that the frame's buffers are faulted in 2 MB at a time instead of 4 KB.
// Nothing is touched here: memory not used is never resident. Where the kernel has no huge pages
// for the process this changes nothing but the heap's size.
void reserve_frame_memory(std::size_t bytes);

}  // namespace shadescan
