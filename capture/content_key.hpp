#pragma once
// A stable identity of an input file: the same name and bytes always give the same key.

#include <span>
#include <string>
#include <string_view>

namespace shadescan {

// 16 hex digits of FNV-1a 64 (base/hash.hpp) over the name, a NUL, then the bytes. Not
// cryptographic: it only has to tell apart the inputs of one inbox, and a collision costs one
// replaced model, not security.
std::string content_key(std::string_view name, std::span<const unsigned char> bytes);

}  // namespace shadescan
