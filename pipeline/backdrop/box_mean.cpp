#include "pipeline/backdrop/box_mean.hpp"

#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace shadescan {
namespace {

// OpenCV's division of an 8-bit box sum by its 9 pixels (ColumnSum<ushort, uchar>) is
// ((sum + 4) * 932068) >> 23, 932068 being 2^23 / 9 rounded up. Over the sums a 3 x 3 box of
// 8-bit values can have (0 ... 2295) ((sum + 4) * 7282) >> 16 gives the same quotient every time,
// and in 16 bits it is one instruction (the high half of a 16-bit product) on 8 values at once;
// the 32-bit product has no single SSE2 instruction and cost as much as cv::blur itself.
constexpr std::uint32_t kHalf = 9 / 2;
constexpr std::uint32_t kScale = 7282;

}  // namespace

cv::Mat box_mean_3x3(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  if (bgr.rows < 2 || bgr.cols < 2) {
    cv::Mat out;
    cv::blur(bgr, out, {3, 3});
    return out;
  }
  const int w = bgr.cols, h = bgr.rows, n = 3 * w;
  cv::Mat out(bgr.size(), CV_8UC3);
  // A row's column sums, with one pixel more on each side.
  std::vector<std::uint16_t> sums(static_cast<std::size_t>(n) + 6);
  for (int y = 0; y < h; ++y) {
    // OpenCV's default border reflects about the edge pixel: row -1 is row 1, row h is h - 2.
    const auto* above = bgr.ptr<unsigned char>(y == 0 ? 1 : y - 1);
    const auto* here = bgr.ptr<unsigned char>(y);
    const auto* below = bgr.ptr<unsigned char>(y == h - 1 ? h - 2 : y + 1);
    std::uint16_t* s = sums.data() + 3;
    for (int i = 0; i < n; ++i) s[i] = static_cast<std::uint16_t>(above[i] + here[i] + below[i]);
    for (int c = 0; c < 3; ++c) {
      s[c - 3] = s[3 + c];
      s[n + c] = s[n - 6 + c];
    }
    auto* o = out.ptr<unsigned char>(y);
    for (int i = 0; i < n; ++i) {
      const auto box = static_cast<std::uint16_t>(s[i - 3] + s[i] + s[i + 3] + kHalf);
      o[i] = static_cast<unsigned char>((std::uint32_t{box} * kScale) >> 16);
    }
  }
  return out;
}

}  // namespace shadescan
