#include "pipeline/backdrop/half_coverage.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace shadescan {
namespace {

// Least distance between the two sides' colours, in 8-bit levels (Euclidean over B, G, R), for
// the share to be read at all: sensor noise of ~2.5 levels a channel moves one pixel's share by
// about 4.3 / that distance, 0.36 here, so that a pixel nearer the object's colour or the
// backdrop's than that is still decided by its colour, not by its noise.
constexpr float kLeastContrast = 12.0f;
constexpr int kReach = 2;  // the window's half-width: the sides' means are read within it

}  // namespace

cv::Mat at_half_coverage(const cv::Mat& bgr, const cv::Mat& mask) {
  CV_Assert(bgr.type() == CV_8UC3 && mask.type() == CV_8U && bgr.size() == mask.size());
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::Mat inner, grown;
  // Beyond the frame counts as object for the erosion: an object cut by the frame's edge has no
  // edge to place there.
  cv::erode(mask, inner, k3);
  cv::dilate(mask, grown, k3);
  cv::Mat out = mask.clone();
  const int w = mask.cols, h = mask.rows;
  for (int row = 0; row < h; ++row) {
    const auto* in_row = inner.ptr<unsigned char>(row);
    const auto* grown_row = grown.ptr<unsigned char>(row);
    const auto* c_row = bgr.ptr<cv::Vec3b>(row);
    auto* o = out.ptr<unsigned char>(row);
    for (int col = 0; col < w; ++col) {
      if (!grown_row[col] || in_row[col]) continue;  // not within a pixel of the edge
      cv::Vec3f sum_in(0, 0, 0), sum_out(0, 0, 0);
      int n_in = 0, n_out = 0;
      for (int y = std::max(0, row - kReach); y <= std::min(h - 1, row + kReach); ++y) {
        const auto* i = inner.ptr<unsigned char>(y);
        const auto* g = grown.ptr<unsigned char>(y);
        const auto* c = bgr.ptr<cv::Vec3b>(y);
        for (int x = std::max(0, col - kReach); x <= std::min(w - 1, col + kReach); ++x) {
          if (i[x]) {
            sum_in += cv::Vec3f(c[x][0], c[x][1], c[x][2]);
            ++n_in;
          } else if (!g[x]) {
            sum_out += cv::Vec3f(c[x][0], c[x][1], c[x][2]);
            ++n_out;
          }
        }
      }
      if (n_in == 0 || n_out == 0) continue;
      const cv::Vec3f c_out = sum_out / float(n_out);
      const cv::Vec3f span = sum_in / float(n_in) - c_out;
      const float span2 = span.dot(span);
      if (span2 < kLeastContrast * kLeastContrast) continue;
      const cv::Vec3f c(c_row[col][0], c_row[col][1], c_row[col][2]);
      o[col] = (c - c_out).dot(span) >= 0.5f * span2 ? 255 : 0;
    }
  }
  return out;
}

}  // namespace shadescan
