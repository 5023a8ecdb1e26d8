#pragma once
// One mmap'ed region (a V4L2 MMAP buffer or a libcamera plane), unmapped when it goes away.

#include <sys/mman.h>

#include <cstddef>
#include <span>
#include <utility>

namespace shadescan {

class MappedBuffer {
 public:
  MappedBuffer() = default;
  // nullptr data when mmap failed (errno tells why).
  MappedBuffer(int fd, std::size_t length, off_t offset, int prot = PROT_READ | PROT_WRITE) noexcept
      : length_(length) {
    void* mapped = ::mmap(nullptr, length, prot, MAP_SHARED, fd, offset);
    data_ = mapped == MAP_FAILED ? nullptr : static_cast<unsigned char*>(mapped);
  }
  ~MappedBuffer() {
    if (data_ != nullptr) ::munmap(data_, length_);
  }
  MappedBuffer(MappedBuffer&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), length_(std::exchange(other.length_, 0)) {}
  MappedBuffer& operator=(MappedBuffer&& other) noexcept {
    if (this != &other) {
      if (data_ != nullptr) ::munmap(data_, length_);
      data_ = std::exchange(other.data_, nullptr);
      length_ = std::exchange(other.length_, 0);
    }
    return *this;
  }
  MappedBuffer(const MappedBuffer&) = delete;
  MappedBuffer& operator=(const MappedBuffer&) = delete;

  bool valid() const noexcept { return data_ != nullptr; }
  std::span<const unsigned char> bytes(std::size_t used) const noexcept {
    return {data_, used < length_ ? used : length_};
  }
  std::size_t length() const noexcept { return length_; }

 private:
  unsigned char* data_ = nullptr;
  std::size_t length_ = 0;
};

}  // namespace shadescan
