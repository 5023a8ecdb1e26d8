#pragma once
// Small text helpers shared by every folder: lists in messages, file extensions, errno.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace shadescan {

// "a, b, c": the lists of known names in error messages.
std::string join(const std::vector<std::string>& items, std::string_view separator = ", ");

std::string lowercase(std::string_view text);

// "out/a.PLY" -> "ply" (no dot; empty when there is no extension).
std::string lowercase_extension(const std::filesystem::path& path);

// `text` safe to put on one log or terminal line: control bytes (newline, ESC, DEL ...) and bytes
// that are not valid UTF-8 become \xNN, a backslash becomes \\. File names are whatever bytes
// an inbox writer chose; unescaped, a newline in one would forge a log line of any priority.
std::string printable(std::string_view text);

// "640x480" as {640, 480}: two positive whole numbers separated by 'x' and nothing else (no
// sign, space or unit); nullopt otherwise. The one reading of WIDTHxHEIGHT, for the CLI's
// --size options and the configuration's output.preview_size.
std::optional<std::pair<int, int>> parse_size(std::string_view text);

// strerror(err), thread-safe.
std::string errno_text(int err);

}  // namespace shadescan
