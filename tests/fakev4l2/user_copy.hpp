#pragma once
// The kernel's copy_from_user/copy_to_user for the fake's ioctls: a pointer the caller cannot
// read or write is EFAULT, not a crash inside the fake (v4l2-compliance passes NULL on purpose).

#include <cstddef>

namespace shadescan::fakev4l2 {

// Copies `size` bytes; `in`: from the caller's memory (`from`) into the fake's (`to`), else
// out. 0 or -EFAULT.
int user_copy(void* to, const void* from, std::size_t size, bool in);

}  // namespace shadescan::fakev4l2
