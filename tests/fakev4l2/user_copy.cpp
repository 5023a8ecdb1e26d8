#include "user_copy.hpp"

#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace shadescan::fakev4l2 {

// process_vm_readv and process_vm_writev are the copies that fail with EFAULT as
// copy_from_user does.
int user_copy(void* to, const void* from, std::size_t size, bool in) {
  iovec local{in ? to : const_cast<void*>(from), size};
  iovec remote{in ? const_cast<void*>(from) : to, size};
  const int saved = errno;
  const ssize_t n = in ? process_vm_readv(getpid(), &local, 1, &remote, 1, 0)
                       : process_vm_writev(getpid(), &local, 1, &remote, 1, 0);
  const int why = errno;
  errno = saved;
  if (n == static_cast<ssize_t>(size)) return 0;
  if (n < 0 && why != EFAULT && remote.iov_base != nullptr) {
    // A sandbox without these calls (seccomp, ENOSYS): a plain copy, NULL still refused.
    std::memcpy(to, from, size);
    return 0;
  }
  return -EFAULT;
}

}  // namespace shadescan::fakev4l2
