#pragma once
// "WIDTHxHEIGHT" as the CLI's --size options take it (base/text.hpp reads it).

#include <opencv2/core.hpp>
#include <string>

#include "base/error.hpp"
#include "base/text.hpp"

namespace shadescan::cli {

// Throws Error(usage) naming the option unless the text is two positive whole numbers
// separated by 'x', and nothing else.
inline cv::Size parse_size(const std::string& text, const std::string& option) {
  const auto size = shadescan::parse_size(text);
  if (!size) throw Error(ErrorKind::usage, option + " '" + text + "' is not WIDTHxHEIGHT");
  return {size->first, size->second};
}

}  // namespace shadescan::cli
