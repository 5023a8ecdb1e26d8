#pragma once
// The header of a .ply file, checked against the PLY grammar before OpenMesh sees the file.
// OpenMesh's .ply header reader trusts it: fuzzing found headers on which it never returns (one
// cut short before `end_header`, one with an element count that is not a number), and a count
// far beyond the file's bytes makes it reserve gigabytes. read_model refuses such a file at once,
// instead of waiting out its reader child.

#include <cstdint>
#include <string_view>

namespace shadescan {

// Throws Error(bad_input) saying what is wrong when `file` (the whole file, or at least its
// first megabyte) does not start with a well-formed header: `ply`, `format <ascii |
// binary_little_endian | binary_big_endian> 1.0`, `element <name> <count>` each followed by its
// `property <type> <name>` or `property list <type> <type> <name>` lines, `comment` and
// `obj_info` lines anywhere after `ply`, and `end_header`; or when an element has no property, or
// its elements need more bytes than the file has (`file_bytes`, the file's size). A header
// longer than `file` (1 MiB in read_model) is refused as having no end.
void check_ply_header(std::string_view file, std::uint64_t file_bytes);

}  // namespace shadescan
