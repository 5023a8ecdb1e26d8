#include "pipeline/backdrop/rim_bands.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "pipeline/backdrop/colour_test.hpp"
#include "pipeline/backdrop/sharp_step.hpp"

namespace shadescan {
namespace {

// How far a rim's darkness reaches past the colour test's edge: 3-5 px on the clean renders.
constexpr int rim_reach = 6;
// The share of the band's outer edge near a pixel (within 2 rim_reach) that must be such a step.
constexpr double sharp_share = 0.7;

// Pixel states of the search.
constexpr unsigned char unseen = 0, looked_at = 1, in_band = 2;

}  // namespace

cv::Mat with_rim_bands(const cv::Mat& mask, const cv::Mat& bgr, const cv::Mat& smooth,
                       const BackdropModel& backdrop) {
  CV_Assert(mask.type() == CV_8U && bgr.type() == CV_8UC3 && smooth.type() == CV_8UC3 &&
            mask.size() == bgr.size() && smooth.size() == bgr.size());
  const int w = bgr.cols, h = bgr.rows;
  // Only the pixels near the mask are ever looked at: a breadth-first search from its edge
  // through the pixels the colour test with the pixel's own floor calls object, rim_reach steps.
  cv::Mat state = cv::Mat::zeros(bgr.size(), CV_8U);
  std::vector<cv::Point> layer, next, band;
  const ColourTest own_floor(backdrop, 1, ChromaFloor::pixel);
  auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    unsigned char& s = state.at<unsigned char>(y, x);
    if (s != unseen || mask.at<unsigned char>(y, x) != 0) return;
    s = looked_at;
    if (own_floor(smooth.at<cv::Vec3b>(y, x), backdrop.brightness.at<float>(y, x),
                  backdrop_chroma_at(backdrop, y, x)) < test_level)
      return;
    s = in_band;
    next.emplace_back(x, y);
  };
  {
    // An outside pixel next to the mask (a 4-neighbour in it) is the search's first step.
    cv::Mat grown;
    cv::dilate(mask, grown, cv::getStructuringElement(cv::MORPH_CROSS, {3, 3}), {-1, -1}, 1,
               cv::BORDER_CONSTANT, cv::Scalar(0));
    std::vector<cv::Point> first;
    cv::findNonZero(grown & ~mask, first);
    for (const cv::Point& p : first) visit(p.x, p.y);
  }
  for (int step = 1; !next.empty(); ++step) {
    layer.swap(next);
    next.clear();
    band.insert(band.end(), layer.begin(), layer.end());
    if (step == rim_reach) break;
    for (const cv::Point& p : layer) {
      visit(p.x - 1, p.y);
      visit(p.x + 1, p.y);
      visit(p.x, p.y - 1);
      visit(p.x, p.y + 1);
    }
  }
  if (band.empty()) return mask;
  // Each band pixel's outer edge: how many of its sides face the outside, and how many of
  // those are a silhouette's sharp step; counted in the band's bounding box, widened by the
  // window they are summed over below.
  const int window = 4 * rim_reach + 1;
  cv::Rect box = cv::boundingRect(band);
  box = cv::Rect(box.x - window / 2, box.y - window / 2, box.width + window, box.height + window) &
        cv::Rect(0, 0, w, h);
  cv::Mat edge = cv::Mat::zeros(box.size(), CV_8U), sharp = edge.clone();
  const cv::Point origin = box.tl();
  for (const cv::Point& p : band) {
    const float darkest = darkest_around(bgr, p);
    const cv::Point around[] = {{p.x - 1, p.y}, {p.x + 1, p.y}, {p.x, p.y - 1}, {p.x, p.y + 1}};
    for (const cv::Point& q : around) {
      if (q.x < 0 || q.y < 0 || q.x >= w || q.y >= h) continue;
      if (mask.at<unsigned char>(q) != 0 || state.at<unsigned char>(q) == in_band) continue;
      ++edge.at<unsigned char>(p - origin);
      if (is_sharp_step(bgr, backdrop, p, q, darkest)) ++sharp.at<unsigned char>(p - origin);
    }
  }
  // A band pixel is taken where the outer edge around it, within the band's reach, is mostly
  // sharp: a rim band running on from lit paper into the object's own cast shadow is taken
  // along the paper and left along the shadow.
  cv::Mat edges, sharps;  // sums over the window, at most 4 x 25 x 25
  cv::boxFilter(edge, edges, CV_16U, {window, window}, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::boxFilter(sharp, sharps, CV_16U, {window, window}, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::Mat out = mask.clone();
  for (const cv::Point& p : band) {
    const double e = edges.at<unsigned short>(p - origin);
    if (e >= 3 && sharps.at<unsigned short>(p - origin) >= sharp_share * e)
      out.at<unsigned char>(p) = 255;
  }
  return out;
}

}  // namespace shadescan
