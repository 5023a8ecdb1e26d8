#pragma once
// FNV-1a 64: stable across runs, builds and machines, unlike std::hash, so that records and
// content keys mean the same thing tomorrow. Not cryptographic.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace shadescan {

class Fnv1a {
 public:
  void add(unsigned char byte) {
    hash_ ^= byte;
    hash_ *= 0x100000001b3ULL;
  }
  void add(std::string_view text) {
    for (const char c : text) add(static_cast<unsigned char>(c));
  }
  void add(std::span<const unsigned char> bytes) {
    for (const unsigned char c : bytes) add(c);
  }
  std::uint64_t value() const { return hash_; }
  // 16 lower-case hex digits.
  std::string hex() const;

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace shadescan
