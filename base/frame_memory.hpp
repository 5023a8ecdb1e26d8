#pragma once
// Per-frame buffers (grey image, Canny's gradients, masks: megabytes each) are freed and allocated
// again every frame. glibc hands blocks that large back to the kernel at once, so every frame
// pays for them again in page faults, which on a virtual machine cost more than the pipeline.
// Long-running processes (the daemon, the benchmark) call this once at start.

namespace shadescan {

// Makes malloc keep freed frame-sized blocks for reuse: memory then stays at the peak of one
// frame instead of being returned and faulted in again.
void keep_frame_memory();

}  // namespace shadescan
