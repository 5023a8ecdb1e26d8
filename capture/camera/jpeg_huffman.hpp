#pragma once
// UVC cameras send MJPEG frames without Huffman tables (the UVC payload format implies the
// standard ones of ITU-T T.81 Annex K.3); a JPEG decoder needs them spelled out.

#include <span>
#include <vector>

namespace shadescan {

// True when a DHT segment comes before the first scan.
bool has_huffman_tables(std::span<const unsigned char> jpeg);

// The frame with the four standard tables (luma/chroma, DC/AC) inserted before the first scan.
// Returns the bytes unchanged when the frame already has tables or is not a walkable JPEG.
std::vector<unsigned char> with_standard_huffman_tables(std::span<const unsigned char> jpeg);

}  // namespace shadescan
