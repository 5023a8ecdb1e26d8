#pragma once
// "WIDTHxHEIGHT" as the CLI's --size options take it.

#include <charconv>
#include <opencv2/core.hpp>
#include <string>

#include "base/error.hpp"

namespace shadescan::cli {

// Throws Error(usage) naming the option unless the text is two positive whole numbers
// separated by 'x', and nothing else.
inline cv::Size parse_size(const std::string& text, const std::string& option) {
  const auto at = text.find('x');
  int w = 0, h = 0;
  const char* end = text.data() + text.size();
  bool ok = at != std::string::npos;
  if (ok) {
    const auto a = std::from_chars(text.data(), text.data() + at, w);
    const auto b = std::from_chars(text.data() + at + 1, end, h);
    ok = a.ec == std::errc{} && a.ptr == text.data() + at && b.ec == std::errc{} && b.ptr == end &&
         w > 0 && h > 0;
  }
  if (!ok) throw Error(ErrorKind::usage, option + " '" + text + "' is not WIDTHxHEIGHT");
  return {w, h};
}

}  // namespace shadescan::cli
