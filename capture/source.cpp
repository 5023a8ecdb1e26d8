#include "capture/source.hpp"

namespace shadescan {

const char* to_string(SourceState state) noexcept {
  switch (state) {
    case SourceState::opening:
      return "opening";
    case SourceState::streaming:
      return "streaming";
    case SourceState::waiting:
      return "waiting";
    case SourceState::disconnected:
      return "disconnected";
    case SourceState::finished:
      return "finished";
  }
  return "unknown";
}

}  // namespace shadescan
