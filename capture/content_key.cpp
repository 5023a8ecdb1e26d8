#include "content_key.hpp"

#include <cstdint>
#include <cstdio>

namespace shadescan {

std::string content_key(std::string_view name, std::span<const unsigned char> bytes) {
  constexpr std::uint64_t offset_basis = 0xcbf29ce484222325ULL;
  constexpr std::uint64_t prime = 0x100000001b3ULL;
  std::uint64_t h = offset_basis;
  auto mix = [&](unsigned char c) {
    h ^= c;
    h *= prime;
  };
  for (const char c : name) mix(static_cast<unsigned char>(c));
  mix(0);
  for (const unsigned char c : bytes) mix(c);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

}  // namespace shadescan
