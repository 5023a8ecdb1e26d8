#include "io/ply_header.hpp"

#include <array>
#include <charconv>
#include <string>
#include <vector>

#include "base/error.hpp"

namespace shadescan {
namespace {

[[noreturn]] void refuse(const std::string& why) {
  throw Error(ErrorKind::bad_input, "not a valid .ply (" + why + ")");
}

// Bytes of a scalar type in a binary file; 0 for a name that is not a PLY type.
std::size_t type_bytes(std::string_view t) {
  static constexpr std::array<std::pair<std::string_view, std::size_t>, 16> types{{{"char", 1},
                                                                                   {"uchar", 1},
                                                                                   {"int8", 1},
                                                                                   {"uint8", 1},
                                                                                   {"short", 2},
                                                                                   {"ushort", 2},
                                                                                   {"int16", 2},
                                                                                   {"uint16", 2},
                                                                                   {"int", 4},
                                                                                   {"uint", 4},
                                                                                   {"int32", 4},
                                                                                   {"uint32", 4},
                                                                                   {"float", 4},
                                                                                   {"float32", 4},
                                                                                   {"double", 8},
                                                                                   {"float64", 8}}};
  for (const auto& [name, bytes] : types)
    if (name == t) return bytes;
  return 0;
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

struct Element {
  std::uint64_t count = 0;
  std::uint64_t min_bytes = 0;  // the least one of its items takes in the file
};

}  // namespace

void check_ply_header(std::string_view file, std::uint64_t file_bytes) {
  bool binary = false;
  bool format_seen = false;
  std::vector<Element> elements;
  std::size_t pos = 0;
  for (int line_no = 1;; ++line_no) {
    const std::size_t end = file.find('\n', pos);
    if (end == std::string_view::npos) refuse("its header has no end_header line");
    std::string_view line = file.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    for (const char c : line)
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') refuse("a control byte in its header");
    const auto w = words(line);
    const std::string at = " at header line " + std::to_string(line_no);
    if (line_no == 1) {
      if (w.size() != 1 || w[0] != "ply") refuse("it does not start with ply");
      continue;
    }
    if (w.empty()) refuse("an empty line" + at);
    const std::string_view key = w[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      if (w.size() != 1) refuse("words after end_header" + at);
      break;
    }
    if (key == "format") {
      if (format_seen || !elements.empty()) refuse("format not before every element" + at);
      format_seen = true;
      if (w.size() != 3 || w[2] != "1.0") refuse("a format other than 1.0" + at);
      if (w[1] == "binary_little_endian" || w[1] == "binary_big_endian") {
        binary = true;
      } else if (w[1] != "ascii") {
        refuse("an unknown format" + at);
      }
    } else if (key == "element") {
      if (!format_seen) refuse("an element before the format line" + at);
      if (!elements.empty() && elements.back().min_bytes == 0)
        refuse("an element without properties" + at);
      if (w.size() != 3) refuse("an element line not of 3 words" + at);
      Element e;
      const auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || p != w[2].data() + w[2].size() || e.count > (1u << 31))
        refuse("an element count that is not a number up to 2^31" + at);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) refuse("a property before any element" + at);
      std::size_t bytes = 0;
      if (w.size() == 3) {
        bytes = type_bytes(w[1]);
      } else if (w.size() == 5 && w[1] == "list" && type_bytes(w[3]) != 0) {
        bytes = type_bytes(w[2]);  // the count alone: a list may be empty
      }
      if (bytes == 0) refuse("a property line that is not <type> <name> or list" + at);
      // An ASCII value takes a digit and a separator at least.
      elements.back().min_bytes += binary ? bytes : 2;
    } else {
      refuse("an unknown keyword" + at);
    }
  }
  if (!format_seen) refuse("no format line");
  // An element of no properties would let any count through the size check below.
  if (!elements.empty() && elements.back().min_bytes == 0) refuse("an element without properties");
  const std::uint64_t data = file_bytes > pos ? file_bytes - pos : 0;
  // Each term is below 2^31 * 2^23 (a 1 MiB header has fewer than 2^20 properties) and the sum
  // stops growing once it passes `data`: no overflow.
  std::uint64_t need = 0;
  for (const Element& e : elements) {
    need += e.count * e.min_bytes;
    if (need > data) break;
  }
  if (need > data)
    refuse("its elements need " + std::to_string(need) + " bytes, the file has " +
           std::to_string(data) + " after its header");
}

}  // namespace shadescan
