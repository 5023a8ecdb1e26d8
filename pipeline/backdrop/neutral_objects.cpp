#include "pipeline/backdrop/neutral_objects.hpp"

#include <opencv2/imgproc.hpp>
#include <vector>

#include "pipeline/backdrop/colour_test.hpp"
#include "pipeline/backdrop/sharp_step.hpp"
#include "pipeline/paper/outline.hpp"

namespace shadescan {
namespace {

// How far a dim region must stay from the mask's coloured objects to be free-standing: a shadow,
// or the shaded side, of such an object touches it.
constexpr int apart = 3;
// Around a region, the paper's outline is looked for this far (px) beyond its bounds.
constexpr int margin = 8;
// The least share of a part's outline that is a sharp step. Through the kiosk camera a neutral
// object's outline is a step onto the paper on its lit side only: on the far side it meets its
// own cast shadow, as dark as its shaded rim (shares 0.1-0.8 were measured); a shadow alone
// shows next to none.
constexpr double sharp_outline = 0.2;
// The step's far side may be paper of any brightness: an object resting on the paper darkens it
// next to itself (the sky it hides), to 0.7-0.8 of the lit paper, and the rim bands' condition
// of lit paper there left no neutral object of the kiosk renders a sharp pixel.
constexpr float any_paper = 0.0f;

// An object the mask holds of the paper's own colour: fewer than this share of its pixels are of
// another colour (test_object); it was found by its level (test_level: darker than any shadow,
// or brighter than the paper), and the rest of it, dim like a shadow, was left out.
constexpr double neutral_chroma = 0.2;

// The 8-connected components of `mask` (CV_32S labels, 0 the background) and their areas and
// boxes. Grana's labelling, not OpenCV 4.6's default (Spaghetti): the same labels and statistics,
// but the default spends ~1.1 of its 1.3 ms at 640x480 on the statistics, and this runs on
// every frame.
int components_with_stats(const cv::Mat& mask, cv::Mat& labels, cv::Mat& stats) {
  cv::Mat centroids;
  return cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S, cv::CCL_GRANA);
}

// The mask's objects (255) of the paper's own colour, by neutral_chroma: `pixels` the colour
// test's classes. Empty when there are too few pixels of the paper's colour for one.
cv::Mat neutral_components(const cv::Mat& mask, const cv::Mat& pixels, double min_area) {
  const cv::Mat level = pixels == test_level;
  // A frame of coloured objects (nearly all) has a few such pixels (highlights, the darkest
  // rims): far fewer than one neutral object of the least area needs.
  if (cv::countNonZero(level) < (1 - neutral_chroma) * min_area) return {};
  cv::Mat labels, stats;
  const int count = components_with_stats(mask, labels, stats);
  std::vector<int> coloured(static_cast<std::size_t>(count), 0);
  for (int y = 0; y < mask.rows; ++y) {
    const auto* l = labels.ptr<int>(y);
    const auto* c = pixels.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (l[x] != 0 && c[x] == test_object) ++coloured[l[x]];
  }
  std::vector<unsigned char> neutral(coloured.size(), 0);
  bool any = false;
  for (int label = 1; label < count; ++label) {
    neutral[label] =
        coloured[label] < neutral_chroma * stats.at<int>(label, cv::CC_STAT_AREA) ? 255 : 0;
    any = any || neutral[label] != 0;
  }
  if (!any) return {};
  cv::Mat out(mask.size(), CV_8U);
  for (int y = 0; y < mask.rows; ++y) {
    const auto* l = labels.ptr<int>(y);
    auto* o = out.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x) o[x] = neutral[l[x]];
  }
  return out;
}

// The share of the outline of each labelled part (CV_32S, 0 none) of `crop` that is a sharp
// step out of it, by label.
std::vector<double> sharp_shares(const cv::Mat& parts, int count, const cv::Mat& bgr, cv::Rect crop,
                                 const BackdropModel& backdrop) {
  std::vector<int> edge(static_cast<std::size_t>(count), 0), sharp(edge.size(), 0);
  for (int y = 0; y < parts.rows; ++y) {
    const auto* l = parts.ptr<int>(y);
    for (int x = 0; x < parts.cols; ++x) {
      const int part = l[x];
      if (part == 0) continue;
      const cv::Point p(x + crop.x, y + crop.y);
      bool outline = false;
      float darkest = 0;
      const cv::Point beside[] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
      for (const cv::Point& b : beside) {
        if (b.x < 0 || b.y < 0 || b.x >= parts.cols || b.y >= parts.rows) continue;
        if (parts.at<int>(b) == part) continue;
        if (!outline) darkest = darkest_around(bgr, p);
        outline = true;
        ++edge[part];
        if (is_sharp_step(bgr, backdrop, p, b + crop.tl(), darkest, any_paper)) ++sharp[part];
      }
    }
  }
  std::vector<double> share(edge.size(), 0.0);
  for (std::size_t i = 1; i < share.size(); ++i)
    share[i] = edge[i] > 0 ? double(sharp[i]) / edge[i] : 0.0;
  return share;
}

}  // namespace

cv::Mat with_neutral_objects(const cv::Mat& mask, const cv::Mat& pixels, const cv::Mat& bgr,
                             const BackdropModel& backdrop, const Params& params, double min_area) {
  CV_Assert(mask.type() == CV_8U && pixels.type() == CV_8U && bgr.type() == CV_8UC3 &&
            mask.size() == bgr.size() && pixels.size() == bgr.size());
  // An object of the paper's colour the mask holds in part (its darkest or brightest pixels) is
  // looked at whole, with the dim rest of it.
  const cv::Mat neutral = neutral_components(mask, pixels, min_area);
  const cv::Mat coloured = neutral.empty() ? mask : mask & ~neutral;
  cv::Mat candidate = (pixels != test_backdrop) & ~mask;
  cv::morphologyEx(candidate, candidate, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
  if (!neutral.empty()) candidate |= neutral;
  cv::Mat labels, stats;
  const int count = components_with_stats(candidate, labels, stats);
  std::vector<char> wanted(static_cast<std::size_t>(count), 0);
  bool any = false;
  for (int label = 1; label < count; ++label) {
    wanted[label] = stats.at<int>(label, cv::CC_STAT_AREA) >= min_area;
    any = any || wanted[label];
  }
  if (!any) return mask;
  {
    // A region against a coloured object is that object's shadow or shading.
    cv::Mat near;
    cv::dilate(coloured, near,
               cv::getStructuringElement(cv::MORPH_RECT, {2 * apart + 1, 2 * apart + 1}));
    for (int y = 0; y < near.rows; ++y) {
      const auto* l = labels.ptr<int>(y);
      const auto* n = near.ptr<unsigned char>(y);
      for (int x = 0; x < near.cols; ++x)
        if (n[x] != 0) wanted[l[x]] = 0;
    }
  }
  Params canny = params;
  canny.max_objects = 0;
  cv::Mat out = mask.clone();
  for (int label = 1; label < count; ++label) {
    if (!wanted[label]) continue;
    const cv::Rect box(
        stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
        stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    const cv::Rect around =
        cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
        cv::Rect(0, 0, bgr.cols, bgr.rows);
    // The region within its outer outline: a white object's lit top reads as paper.
    cv::Mat filled = cv::Mat::zeros(around.size(), CV_8U);
    {
      std::vector<std::vector<cv::Point>> outer;
      cv::findContours(labels(around) == label, outer, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      cv::drawContours(filled, outer, -1, cv::Scalar(255), cv::FILLED);
    }
    // The region holds the object and the paper it darkens (its shadow, the contact's dim paper
    // around it); the paper's outline there follows the object's steep edge and none of the
    // contact's soft one: where the lamp is near the lens it is the object alone, where the lamp
    // is off the axis it follows the shadow's penumbra too.
    const cv::Mat edged = find_outline(bgr(around), canny).mask & filled;
    cv::Mat parts, part_stats;
    const int part_count = components_with_stats(edged, parts, part_stats);
    const std::vector<double> share = sharp_shares(parts, part_count, bgr, around, backdrop);
    cv::Mat taken = out(around);
    for (int part = 1; part < part_count; ++part) {
      if (part_stats.at<int>(part, cv::CC_STAT_AREA) >= min_area && share[part] >= sharp_outline)
        taken.setTo(255, parts == part);
    }
  }
  return out;
}

}  // namespace shadescan
