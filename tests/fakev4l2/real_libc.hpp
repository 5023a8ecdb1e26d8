#pragma once
// The libc functions the fake wraps, resolved with dlsym(RTLD_NEXT) so the fake's own work
// (buffers, eventfds) never loops back into its wrappers.

#include <poll.h>
#include <sys/select.h>
#include <sys/stat.h>
#include <sys/types.h>

#include <cstddef>

namespace shadescan::fakev4l2::real {

int open(const char* path, int flags, mode_t mode);
int openat(int dirfd, const char* path, int flags, mode_t mode);
int close(int fd);
int ioctl(int fd, unsigned long request, void* arg);
void* mmap(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset);
int munmap(void* addr, std::size_t length);
int poll(pollfd* fds, nfds_t count, int timeout);
int select(int nfds, fd_set* readfds, fd_set* writefds, fd_set* exceptfds, timeval* timeout);
ssize_t read(int fd, void* buffer, std::size_t count);
int fstatat(int dirfd, const char* path, struct stat* out, int flags);
long syscall6(long number, long a, long b, long c, long d, long e, long f);

}  // namespace shadescan::fakev4l2::real
