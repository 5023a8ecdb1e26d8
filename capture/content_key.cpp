#include "capture/content_key.hpp"

#include "base/hash.hpp"

namespace shadescan {

std::string content_key(std::string_view name, std::span<const unsigned char> bytes) {
  Fnv1a h;
  h.add(name);
  h.add(static_cast<unsigned char>(0));
  h.add(bytes);
  return h.hex();
}

}  // namespace shadescan
