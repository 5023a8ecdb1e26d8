#include "base/hash.hpp"

#include <cstdio>

namespace shadescan {

std::string Fnv1a::hex() const {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_));
  return text;
}

}  // namespace shadescan
