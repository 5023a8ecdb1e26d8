#include "pipeline/backdrop/backdrop_outline.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "base/order_statistics.hpp"
#include "pipeline/backdrop/box_mean.hpp"
#include "pipeline/backdrop/colour_test.hpp"
#include "pipeline/backdrop/half_coverage.hpp"
#include "pipeline/backdrop/neutral_objects.hpp"
#include "pipeline/backdrop/rim_bands.hpp"
#include "pipeline/backdrop/shaded_parts.hpp"

namespace shadescan {
namespace {

// Of the darker pixels in a hole, the median share of the backdrop's brightness at least this:
// a face's shading (a patch of the backdrop's colour painted on the object, S = cos of a slope
// under ~50 deg). Darker is a shadow: the backdrop seen through the hole, in the object's own
// shadow (a lamp beside an animal darkens the paper between its legs to the ambient share,
// 0.2-0.4 of the lit paper).
constexpr float shaded_face = 0.6f;

// The median of `ratio` (the pixel's brightness over the backdrop's there) over `pixels`.
float median_ratio(const cv::Mat& bgr, const cv::Mat& brightness, const cv::Mat& pixels) {
  std::vector<float> ratio;
  for (int row = 0; row < pixels.rows; ++row) {
    const auto* in = pixels.ptr<unsigned char>(row);
    const auto* p = bgr.ptr<cv::Vec3b>(row);
    const auto* e = brightness.ptr<float>(row);
    for (int col = 0; col < pixels.cols; ++col) {
      if (in[col] != 0 && e[col] > 0)
        ratio.push_back((float(p[col][0]) + p[col][1] + p[col][2]) / (3 * e[col]));
    }
  }
  return median_in_place(ratio);
}

// A hole that is a patch of the backdrop's colour painted on the object, lit brighter than
// the dim holes above: a white label on a dome. It holds no edge inside, where a real hole
// holds the object's edge wherever the object's pale rim reads as paper too, and either
//  - passes without a step into object pixels of the backdrop's colour that are brighter than
//    the backdrop (test_level): the patch's lit part, its less lit part reading as the paper.
//    The paper seen through a real hole meets the object's edge in a step, however pale the
//    object; across the brightness at which test_level begins, two neighbours on one smooth
//    face differ by little;
//  - or reads at least shaded_face of the lit backdrop and changes across its width by more
//    than the paper's texture and the fall-off's fit leave (over a plane fitted to its
//    brightness over the backdrop's): the face's shading. The paper seen through a hole, lit,
//    is as flat as the paper round the object.
// Measured on the kiosk's patches scene, whose white patch read as paper on 14 of 60 draws
// (a hole of 1,300-3,400 px, the dome dented round it, NRMSE 0.076-0.135 against 0.03): edges
// inside 0-0.4 % of its pixels, the brightness across it 0.17-0.31 of the backdrop's. The
// scanned animals' real holes: 11-35 % edges (in shadow, 0.15-0.6 of the backdrop), but one
// draw of four of a dragon's gap below its head none, beside the head's edge, which is level
// by being darker than any shadow: taken for pale it was filled (kiosk draw 18, NRMSE 0.151 ->
// 0.173). All on the 3x3 means the colour test reads.
constexpr float kInnerStep = 0.03f;        // |dB| + |dG| + |dR| over the backdrop's B + G + R
constexpr float kInnerEdgeShare = 0.02f;   // of the hole's pixels beside such a step
constexpr float kPaleBorderShare = 0.25f;  // of the hole's border beside pale object pixels
constexpr float kSmoothStep = 0.05f;       // the median step there, B + G + R over the backdrop's
constexpr double kShadedRange = 0.1;       // brightness over the backdrop's, across the hole

bool is_painted_patch(const cv::Mat& hole, const cv::Mat& pixels, const cv::Mat& smooth,
                      const cv::Mat& brightness) {
  auto sum = [&](cv::Point p) {
    const cv::Vec3b c = smooth.at<cv::Vec3b>(p);
    return float(c[0]) + c[1] + c[2];
  };
  auto l1 = [&](cv::Point p, cv::Point q) {
    const cv::Vec3b a = smooth.at<cv::Vec3b>(p), b = smooth.at<cv::Vec3b>(q);
    return std::abs(float(a[0]) - b[0]) + std::abs(float(a[1]) - b[1]) +
           std::abs(float(a[2]) - b[2]);
  };
  int border = 0, area = 0, edges = 0;
  std::vector<float> steps;
  // The plane r = a + b x + c y through the brightness over the backdrop's, by least squares.
  cv::Matx33d ata = cv::Matx33d::zeros();
  cv::Vec3d atb(0, 0, 0);
  for (int row = 0; row < hole.rows; ++row) {
    for (int col = 0; col < hole.cols; ++col) {
      if (hole.at<unsigned char>(row, col) == 0) continue;
      const cv::Point p(col, row);
      const float lit = 3 * brightness.at<float>(p);
      if (lit <= 0) continue;
      ++area;
      const cv::Vec3d at(1, col, row);
      ata += at * at.t();
      atb += at * (sum(p) / lit);
      bool edge = false, inner_edge = false;
      float least = -1;
      for (const cv::Point q : {cv::Point(col - 1, row), cv::Point(col + 1, row),
                                cv::Point(col, row - 1), cv::Point(col, row + 1)}) {
        if (q.x < 0 || q.y < 0 || q.x >= hole.cols || q.y >= hole.rows) continue;
        if (hole.at<unsigned char>(q) != 0) {
          inner_edge = inner_edge || l1(p, q) > kInnerStep * lit;
          continue;
        }
        edge = true;
        // test_level is also what is darker than any shadow: only the pale side counts.
        if (pixels.at<unsigned char>(q) != test_level || sum(q) <= lit) continue;
        const float step = std::abs(sum(q) - sum(p)) / lit;
        least = least < 0 ? step : std::min(least, step);
      }
      if (inner_edge) ++edges;
      if (!edge) continue;
      ++border;
      if (least >= 0) steps.push_back(least);
    }
  }
  if (area < 3 || static_cast<float>(edges) > kInnerEdgeShare * area) return false;
  if (border > 0 && static_cast<float>(steps.size()) >= kPaleBorderShare * border &&
      median_in_place(steps) < kSmoothStep)
    return true;
  cv::Vec3d plane;
  if (!cv::solve(ata, atb, plane, cv::DECOMP_CHOLESKY)) return false;
  const double n = area;
  const cv::Vec2d centre(ata(0, 1) / n, ata(0, 2) / n);
  const double level = plane[0] + plane[1] * centre[0] + plane[2] * centre[1];
  const double across = std::hypot(plane[1], plane[2]) * 2 * std::sqrt(n / std::numbers::pi);
  return level >= shaded_face && across > kShadedRange;
}

// The 3x3 mean the colour test reads: sensor noise and JPEG blocks would otherwise decide
// single pixels.
cv::Mat three_by_three_mean(const cv::Mat& bgr) { return box_mean_3x3(bgr); }

cv::Mat object_pixels_of(const cv::Mat& bgr, const cv::Mat& smooth, const BackdropModel& backdrop) {
  CV_Assert(bgr.type() == CV_8UC3 && backdrop.brightness.size() == bgr.size());
  const ColourTest test(backdrop, 1);
  // One plane a channel: the loop below then reads each with unit stride and vectorises (the
  // pipeline is built without trapping maths, which would keep the comparisons from it).
  cv::Mat planes[3];
  cv::split(smooth, planes);
  cv::Mat out(bgr.size(), CV_8U);
  const bool one_chroma = backdrop.chroma_map.empty();
  const float ref_b = backdrop.chroma[0], ref_g = backdrop.chroma[1];
  const int cols = bgr.cols;  // in a local: a store through `o` could otherwise change it
  for (int row = 0; row < bgr.rows; ++row) {
    const auto* b = planes[0].ptr<unsigned char>(row);
    const auto* g = planes[1].ptr<unsigned char>(row);
    const auto* r = planes[2].ptr<unsigned char>(row);
    const auto* expected = backdrop.brightness.ptr<float>(row);
    auto* o = out.ptr<unsigned char>(row);
    if (one_chroma) {
      for (int col = 0; col < cols; ++col)
        o[col] = test(b[col], g[col], r[col], expected[col], ref_b, ref_g);
    } else {
      const auto* ref = backdrop.chroma_map.ptr<cv::Vec2f>(row);
      for (int col = 0; col < cols; ++col)
        o[col] = test(b[col], g[col], r[col], expected[col], ref[col][0], ref[col][1]);
    }
  }
  return out;
}

cv::Mat backdrop_mask_of(const cv::Mat& bgr, const cv::Mat& smooth, const BackdropModel& backdrop,
                         const Params& params) {
  const cv::Mat pixels = object_pixels_of(bgr, smooth, backdrop);
  cv::Mat mask = pixels >= test_level;
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, k3);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, k5);

  const double frame = static_cast<double>(bgr.total());
  const double min_area = std::max(16.0, params.min_object_area * frame);
  // Holes: a small one is filled (a highlight, a speck of the paper's colour), and so is one
  // mostly darker than the backdrop as a face is by its slope: a patch of the backdrop's colour
  // painted on the object, and one lit brighter that holds no edge (is_painted_patch). A hole the
  // object has (a handle's, between legs) shows the backdrop, lit or in the object's shadow, and is
  // kept.
  {
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Vec4i> hierarchy;
    cv::findContours(mask.clone(), contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
    for (std::size_t i = 0; i < contours.size(); ++i) {
      if (hierarchy[i][3] < 0) continue;  // an outer boundary
      const cv::Rect box = cv::boundingRect(contours[i]);
      cv::Mat hole = cv::Mat::zeros(box.size(), CV_8U);
      cv::drawContours(hole, contours, static_cast<int>(i), cv::Scalar(255), cv::FILLED, cv::LINE_8,
                       cv::noArray(), 0, -box.tl());
      hole &= ~mask(box);  // the backdrop pixels inside it
      const int area = cv::countNonZero(hole);
      const cv::Mat dim = hole & (pixels(box) == test_dim);
      const int darker = cv::countNonZero(dim);
      const bool painted =
          area < 0.1 * min_area ||
          (2 * darker > area &&
           median_ratio(bgr(box), backdrop.brightness(box), dim) >= shaded_face) ||
          is_painted_patch(hole, pixels(box), smooth(box), backdrop.brightness(box));
      if (painted) mask(box) |= hole;
    }
  }
  // The 3x3 mean (and a JPEG's half-resolution colour) carries an object's colour a pixel out
  // onto the backdrop: the mask's edge pixels must be object on their own as well.
  cv::Mat inner;
  cv::erode(mask, inner, k3);
  const ColourTest edge_test(backdrop, edge_spread);
  for (int row = 0; row < mask.rows; ++row) {
    const auto* p = bgr.ptr<cv::Vec3b>(row);
    const auto* expected = backdrop.brightness.ptr<float>(row);
    const auto* in = inner.ptr<unsigned char>(row);
    auto* m = mask.ptr<unsigned char>(row);
    for (int col = 0; col < mask.cols; ++col) {
      if (!m[col] || in[col]) continue;
      if (edge_test(p[col], expected[col], backdrop_chroma_at(backdrop, row, col)) < test_level)
        m[col] = 0;
    }
  }
  // Objects: components of at least min_area (outer area less holes).
  {
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Vec4i> hierarchy;
    cv::findContours(mask.clone(), contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
    for (std::size_t i = 0; i < contours.size(); ++i) {
      if (hierarchy[i][3] >= 0) continue;
      double area = cv::contourArea(contours[i]);
      for (int h = hierarchy[i][2]; h >= 0; h = hierarchy[h][0])
        area -= cv::contourArea(contours[h]);
      if (area < min_area)
        cv::drawContours(mask, contours, static_cast<int>(i), cv::Scalar(0), cv::FILLED);
    }
  }
  mask = with_shaded_parts(mask, pixels, bgr, backdrop, params);
  return with_neutral_objects(mask, pixels, bgr, backdrop, params, min_area);
}

}  // namespace

cv::Mat object_pixels(const cv::Mat& bgr, const BackdropModel& backdrop) {
  return object_pixels_of(bgr, three_by_three_mean(bgr), backdrop);
}

cv::Mat backdrop_mask(const cv::Mat& bgr, const BackdropModel& backdrop, const Params& params) {
  return backdrop_mask_of(bgr, three_by_three_mean(bgr), backdrop, params);
}

Outline backdrop_outline(const cv::Mat& bgr, const BackdropModel& backdrop, const Params& params) {
  const cv::Mat smooth = three_by_three_mean(bgr);
  Outline by_colour = outline_from_mask(backdrop_mask_of(bgr, smooth, backdrop, params), params);
  Outline out = outline_from_mask(
      at_half_coverage(bgr, with_rim_bands(by_colour.mask, bgr, smooth, backdrop)), params);
  out.read_mask = std::move(by_colour.mask);
  return out;
}

void read_within_the_edge(Outline& outline) {
  // A vase's mouth against grey paper: 186 183 185 on the row above, 170 177 197 on the row
  // beside it. Read, that row was seeded and pinned the mouth, at its full height, to the
  // backdrop's (640x480, kiosk draws 40-119, held out: the vase 0.113 -> 0.084). At 1920x1080,
  // on the work frame, dropping what the edge gave back lost a little (kiosk draws 0-7: mean
  // 0.1922 -> 0.1934).
  if (!outline.read_mask.empty()) outline.read_mask &= outline.mask;
}

}  // namespace shadescan
