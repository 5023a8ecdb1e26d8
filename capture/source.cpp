#include "capture/source.hpp"

#include "io/image_decode.hpp"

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

void decode_frame(Frame& frame) {
  if (!frame.failure && frame.bgr.empty() && !frame.encoded.empty()) {
    try {
      frame.bgr = decode_image(frame.encoded, frame.max_pixels);
    } catch (const Error& e) {
      frame.failure = e;
    } catch (const std::exception& e) {
      frame.failure = Error(ErrorKind::bad_input, e.what());
    }
  }
  frame.encoded = {};
}

}  // namespace shadescan
