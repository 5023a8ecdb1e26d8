#include "pipeline/backdrop/shaded_parts.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "pipeline/backdrop/colour_test.hpp"

namespace shadescan {
namespace {

// Around the mask, the dim region is looked at this far (px): an animal's ears reach ~40 px out
// of the head the mask holds.
constexpr int margin = 48;
// A part is beside the mask within this many px (the head's own edge and the dilated edge
// between them are up to 5 px wide); its chromaticity is read beyond it, where JPEG no longer
// carries the object's colour onto the paper (round a green bowl the paper's tint is 0.027
// within 5 px, 0.012 at 5-8 px, 0.005 beyond).
constexpr int beside = 5;
constexpr int least_area = 20;
constexpr int least_read = 16;
// The part's mean tint (its chromaticity's distance from the paper's) must be at least `tint`
// and `standard_errors` standard errors. Over the kiosk renders' cast shadows the paper's stays
// within 0.005 of the lit border's in large parts and within 0.015 in small ones, which their
// standard error covers; the shaded sides of cream and white paints read 0.015-0.028.
constexpr double tint = 0.013;
constexpr double standard_errors = 2;
// Neighbouring pixels' chromaticities err together (JPEG's half-resolution colour and its 8x8
// blocks): a part's pixels count as this many fewer independent readings.
constexpr double correlated = 16;
// Where the paper's edges leave a gap between a shaded side and the shadow beside it, the tint
// of each pixel's neighbourhood (the mean over the dim pixels of the 3 x 3 cells of `block` px
// round its own, 15 x 15 px) cuts them apart at `local_tint`, below the parts' own test:
// shadows' neighbourhoods read 0.003-0.008.
constexpr int block = 5;
constexpr float local_tint = 0.008f;

struct Reading {
  int area = 0;
  bool beside_mask = false;
  int read = 0;
  cv::Vec2d sum;
  double squares = 0;
};

bool tinted(const Reading& part) {
  if (part.area < least_area || !part.beside_mask || part.read < least_read) return false;
  const cv::Vec2d mean = part.sum / part.read;
  const double spread = std::sqrt(std::max(0.0, part.squares / part.read - mean.dot(mean)));
  const double error = spread / std::sqrt(part.read / correlated);
  return cv::norm(mean) >= tint + standard_errors * error;
}

}  // namespace

cv::Mat with_shaded_parts(const cv::Mat& mask, const cv::Mat& pixels, const cv::Mat& bgr,
                          const BackdropModel& backdrop, const Params& params) {
  CV_Assert(mask.type() == CV_8U && pixels.type() == CV_8U && bgr.type() == CV_8UC3 &&
            mask.size() == bgr.size() && pixels.size() == bgr.size());
  if (cv::countNonZero(mask) == 0) return mask;
  const cv::Rect box = cv::boundingRect(mask);
  const cv::Rect crop =
      cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
      cv::Rect(0, 0, bgr.cols, bgr.rows);
  const cv::Mat in_mask = mask(crop);
  cv::Mat region = (pixels(crop) == test_dim) & ~in_mask;
  if (cv::countNonZero(region) < least_area) return mask;

  // The paper's edges, closed over a pixel's gap: they cut the object's shaded side from its
  // cast shadow, a step at the silhouette however faint.
  cv::Mat grey, edges;
  cv::cvtColor(bgr(crop), grey, cv::COLOR_BGR2GRAY);
  cv::Canny(grey, edges, params.canny_low, params.canny_high);
  cv::dilate(edges, edges, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  region &= ~edges;

  // Each dim pixel's tint (0 elsewhere), and its sum and count over each `block` x `block` cell,
  // for the neighbourhood's mean: the 3 x 3 cells round a pixel's own.
  cv::Mat tint_of(crop.size(), CV_32FC2, cv::Scalar(0, 0));
  const cv::Size cells((crop.width + block - 1) / block, (crop.height + block - 1) / block);
  cv::Mat cell_tint(cells, CV_32FC2, cv::Scalar(0, 0)), cell_count(cells, CV_32F, cv::Scalar(0));
  for (int y = 0; y < crop.height; ++y) {
    auto* r = region.ptr<unsigned char>(y);
    const auto* p = bgr.ptr<cv::Vec3b>(y + crop.y) + crop.x;
    auto* t = tint_of.ptr<cv::Vec2f>(y);
    auto* ct = cell_tint.ptr<cv::Vec2f>(y / block);
    auto* cn = cell_count.ptr<float>(y / block);
    for (int x = 0; x < crop.width; ++x) {
      const float sum = float(p[x][0]) + p[x][1] + p[x][2];
      if (r[x] == 0 || sum <= 0) {
        r[x] = 0;
        continue;
      }
      const cv::Vec2f ref = backdrop_chroma_at(backdrop, y + crop.y, x + crop.x);
      t[x] = cv::Vec2f(p[x][0] / sum - ref[0], p[x][1] / sum - ref[1]);
      ct[x / block] += t[x];
      cn[x / block] += 1;
    }
  }
  {
    cv::Mat tint_sum, count;
    cv::boxFilter(cell_tint, tint_sum, -1, {3, 3}, {-1, -1}, false, cv::BORDER_CONSTANT);
    cv::boxFilter(cell_count, count, -1, {3, 3}, {-1, -1}, false, cv::BORDER_CONSTANT);
    std::vector<unsigned char> cell_tinted(cells.area());
    for (int y = 0; y < cells.height; ++y)
      for (int x = 0; x < cells.width; ++x) {
        const cv::Vec2f t = tint_sum.at<cv::Vec2f>(y, x);
        const float n = count.at<float>(y, x);
        cell_tinted[std::size_t(y) * cells.width + x] = t.dot(t) >= local_tint * local_tint * n * n;
      }
    for (int y = 0; y < crop.height; ++y) {
      const unsigned char* c = &cell_tinted[std::size_t(y / block) * cells.width];
      auto* r = region.ptr<unsigned char>(y);
      for (int x = 0; x < crop.width; ++x)
        if (c[x / block] == 0) r[x] = 0;
    }
  }
  cv::Mat labels;
  const int count = cv::connectedComponents(region, labels, 4, CV_32S);
  if (count <= 1) return mask;
  // Within `beside` px of the mask (a square's half side: a dilation costs less than a distance
  // transform of the crop).
  cv::Mat near;
  cv::dilate(in_mask, near,
             cv::getStructuringElement(cv::MORPH_RECT, {2 * beside + 1, 2 * beside + 1}));

  std::vector<Reading> parts(static_cast<std::size_t>(count));
  for (int y = 0; y < crop.height; ++y) {
    const auto* l = labels.ptr<int>(y);
    const auto* beside_it = near.ptr<unsigned char>(y);
    const auto* t = tint_of.ptr<cv::Vec2f>(y);
    for (int x = 0; x < crop.width; ++x) {
      if (l[x] == 0) continue;
      Reading& part = parts[static_cast<std::size_t>(l[x])];
      ++part.area;
      if (beside_it[x] != 0) {
        part.beside_mask = true;
        continue;
      }
      const cv::Vec2d tx(t[x][0], t[x][1]);
      ++part.read;
      part.sum += tx;
      part.squares += tx.dot(tx);
    }
  }
  std::vector<unsigned char> taken(parts.size(), 0);
  bool any = false;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    taken[i] = tinted(parts[i]) ? 255 : 0;
    any = any || taken[i] != 0;
  }
  if (!any) return mask;
  cv::Mat out = mask.clone();
  cv::Mat added = out(crop);
  cv::Mat parts_taken(crop.size(), CV_8U);
  for (int y = 0; y < crop.height; ++y) {
    const auto* l = labels.ptr<int>(y);
    auto* t = parts_taken.ptr<unsigned char>(y);
    for (int x = 0; x < crop.width; ++x) t[x] = taken[static_cast<std::size_t>(l[x])];
  }
  added |= parts_taken;
  // The edge band between a part and the mask is the silhouette's step: closed over, next to the
  // parts taken only (the mask's own gaps, between two legs, stay as the colour test left them).
  // (A 5 x 5 closing fills gaps of up to 4 px: the band next to a part lies within 4 px of it.)
  cv::Mat closed, next_to_parts;
  cv::morphologyEx(added, closed, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  cv::dilate(parts_taken, next_to_parts, cv::getStructuringElement(cv::MORPH_RECT, {9, 9}));
  added |= closed & edges & next_to_parts;
  return out;
}

}  // namespace shadescan
