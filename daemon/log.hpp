#pragma once
// Logging to stderr with sd-daemon(3) priority prefixes, so journald keeps each line's level.

#include <string_view>

namespace shadescan {

enum class LogLevel { error = 3, warning = 4, notice = 5, info = 6, debug = 7 };

// One write(2) per line, so lines of different threads never interleave.
void log(LogLevel level, std::string_view message);

}  // namespace shadescan
