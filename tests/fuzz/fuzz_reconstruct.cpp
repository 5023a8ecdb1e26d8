// reconstruct() (pipeline/reconstruct.hpp) on small images, every mode. Input: a flag byte, a
// mode byte (index into modes(), modulo their number), then the image:
//   flag bit 0 clear: a block image, as the tiny-object and pinched-outline defects need: grid
//     width, height (1-16 each) and scale (1-8) bytes, then one BGR triple per cell (missing
//     cells white), each cell scale x scale pixels; at most 64x64 pixels in all;
//   flag bit 0 set: an image file decoded by decode_image with a limit of 64x64 pixels.
// Flag bit 1: also pass a mask, the image's grey thresholded at the next byte (as --mask).
// Every vertex gets a depth, a colour and a pixel; every face names existing vertices.
#include <cstddef>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <string>

#include "base/error.hpp"
#include "fuzz_support.hpp"
#include "io/image_decode.hpp"
#include "pipeline/modes.hpp"
#include "pipeline/reconstruct.hpp"

namespace {

constexpr int max_side = 64;

cv::Mat block_image(shadescan::fuzz::Reader& in) {
  const int gw = 1 + in.u8() % 16;
  const int gh = 1 + in.u8() % 16;
  int scale = 1 + in.u8() % 8;
  while (scale > 1 && (gw * scale > max_side || gh * scale > max_side)) --scale;
  cv::Mat grid(gh, gw, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto cells = in.rest();
  for (std::size_t i = 0; i + 2 < cells.size() && i / 3 < static_cast<std::size_t>(gw * gh);
       i += 3) {
    const int cell = static_cast<int>(i / 3);
    grid.at<cv::Vec3b>(cell / gw, cell % gw) = cv::Vec3b(cells[i], cells[i + 1], cells[i + 2]);
  }
  cv::Mat image;
  cv::resize(grid, image, cv::Size(gw * scale, gh * scale), 0, 0, cv::INTER_NEAREST);
  return image;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shadescan;
  fuzz::Reader in(data, size);
  const std::uint8_t flags = in.u8();
  const auto& all = modes();
  Params params;
  params.mode = all[in.u8() % all.size()].name;
  int threshold = 128;
  if (flags & 2) threshold = in.u8();

  cv::Mat bgr;
  if (flags & 1) {
    try {
      bgr = decode_image(in.rest(), std::int64_t{max_side} * max_side);
    } catch (const Error&) {
      return 0;
    }
  } else {
    bgr = block_image(in);
  }
  cv::Mat mask;
  if (flags & 2) {
    cv::Mat grey;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    cv::threshold(grey, mask, threshold, 255, cv::THRESH_BINARY_INV);  // dark object on white
  }

  try {
    const Reconstruction r = reconstruct(bgr, params, mask);
    const std::size_t n = r.mesh.points.size();
    if (r.depth.size() != n || r.color.size() != n || r.pixels.size() != n)
      fuzz::fail("per-vertex data of another size than the mesh's " + std::to_string(n) +
                 " points (mode " + params.mode + ")");
    for (const auto& face : r.mesh.faces)
      for (const int v : face)
        if (v < 0 || static_cast<std::size_t>(v) >= n)
          fuzz::fail("face names vertex " + std::to_string(v) + " of " + std::to_string(n));
    fuzz::note(params.mode + ": " + std::to_string(n) + " vertices, " +
               std::to_string(r.mesh.faces.size()) + " faces");
  } catch (const Error& e) {
    fuzz::note(std::string("refused: ") + e.what());
  }
  return 0;
}
