#include "pipeline/work_frame.hpp"

#include <algorithm>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "pipeline/backdrop/half_coverage.hpp"

namespace shadescan {
namespace {

// The work mask's blocks over the whole frame.
cv::Mat blocks_of(const cv::Mat& work_mask, int f, cv::Size frame) {
  if (work_mask.empty()) return work_mask;
  cv::Mat covered;
  cv::resize(work_mask, covered, {}, f, f, cv::INTER_NEAREST);
  if (covered.size() == frame) return covered;
  cv::Mat out;
  cv::copyMakeBorder(covered, out, 0, frame.height - covered.rows, 0, frame.width - covered.cols,
                     cv::BORDER_REPLICATE);
  return out;
}

}  // namespace

int work_factor(cv::Size frame, std::int64_t work_pixels) {
  if (work_pixels <= 0) return 1;
  const auto pixels_at = [&](int g) {
    return static_cast<std::int64_t>(frame.width / g) * (frame.height / g);
  };
  int f = 1;
  while (pixels_at(f) > work_pixels && frame.width / (f + 1) > 0 && frame.height / (f + 1) > 0) ++f;
  return f;
}

cv::Mat reduce_frame(const cv::Mat& image, int f) {
  if (f == 1) return image;
  CV_Assert(image.depth() == CV_8U);
  // Not cv::resize's INTER_AREA: for a factor other than 2 it weighs every pixel in floats
  // (2.0 ms at 1920x1080 and f = 3, against 1.4 for these integer sums; the same bytes but where
  // an even f from 4 on gives an exact half, rounded up here and to even there).
  const int channels = image.channels();
  const cv::Size work(image.cols / f, image.rows / f);
  cv::Mat out(work, image.type());
  const auto n = static_cast<std::uint32_t>(f * f);
  // floor(a / n) as (a * reciprocal) >> 32: exact for every a below 2^32 / n.
  const std::uint64_t reciprocal = (std::uint64_t{1} << 32) / n + 1;
  std::vector<std::uint32_t> columns(static_cast<std::size_t>(work.width) * f * channels);
  for (int y = 0; y < work.height; ++y) {
    std::fill(columns.begin(), columns.end(), 0u);
    for (int k = 0; k < f; ++k) {
      const auto* src = image.ptr<unsigned char>(y * f + k);
      for (std::size_t i = 0; i < columns.size(); ++i) columns[i] += src[i];
    }
    auto* dst = out.ptr<unsigned char>(y);
    for (int x = 0; x < work.width; ++x) {
      for (int c = 0; c < channels; ++c) {
        std::uint32_t sum = n / 2;  // rounded to the nearest, as INTER_AREA does
        for (int k = 0; k < f; ++k)
          sum += columns[static_cast<std::size_t>((x * f + k) * channels + c)];
        dst[x * channels + c] = static_cast<unsigned char>((sum * reciprocal) >> 32);
      }
    }
  }
  return out;
}

Outline outline_on_frame(const Outline& work, const cv::Mat& bgr, int f, const Params& params) {
  if (f == 1) return work;
  // One pass re-decides every frame pixel within one of the blocks' staircase; the colour test
  // puts that within about a pixel of the edge (over eight kiosk scenes at 1920x1080, footprint
  // IoU 0.971 with the blocks, 0.973 after one pass, the same after two or four).
  Outline out =
      outline_from_mask(at_half_coverage(bgr, blocks_of(work.mask, f, bgr.size())), params);
  out.read_mask = blocks_of(pixels_read(work), f, bgr.size());
  return out;
}

Params on_work_grid(const Params& params, int f) {
  Params p = params;
  p.grid_step *= f;
  p.sfs_downsample *= f;
  return p;
}

}  // namespace shadescan
