// The daemon's configuration parser (config/config.hpp parse_config): the input is the TOML
// text. Bad text, keys or values are refused with shadescan::Error (kind config); a config that
// parses answers inbox_path and same_source.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "base/error.hpp"
#include "config/config.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadescan;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Config config = parse_config(text, "fuzz.toml");
    (void)inbox_path(config);
    if (!same_source(config.source, config.source)) fuzz::fail("a source differs from itself");
    fuzz::note(std::string("config of a ") + to_string(config.source.kind) + " source");
  } catch (const Error& e) {
    fuzz::note(std::string("refused: ") + e.what());
  }
  return 0;
}
