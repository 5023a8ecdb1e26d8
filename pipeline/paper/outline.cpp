#include "pipeline/paper/outline.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace shadescan {
namespace {

// Components of a binary mask, each outer ring with the holes nested directly in it.
Outline components_of(const cv::Mat& binary, const Params& params) {
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(binary, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);

  std::vector<Component> all;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0) continue;  // a hole: collected with its parent below
    Component c;
    c.outer = std::move(contours[i]);
    c.area = cv::contourArea(c.outer);
    for (int h = hierarchy[i][2]; h >= 0; h = hierarchy[h][0]) {
      c.area -= cv::contourArea(contours[h]);
      c.holes.push_back(std::move(contours[h]));
    }
    all.push_back(std::move(c));
  }
  std::sort(all.begin(), all.end(),
            [](const Component& a, const Component& b) { return a.area > b.area; });

  // A single-pixel-wide sliver has zero contour area; it cannot carry a triangle.
  // max_objects unresolved (auto) is the paper's one object; 0 keeps every one.
  const int limit = params.max_objects == Params::auto_objects ? 1 : params.max_objects;
  Outline out;
  const double min_area = all.empty() ? 0 : std::max(1.0, 0.01 * all.front().area);
  for (auto& c : all) {
    if (limit > 0 && static_cast<int>(out.components.size()) >= limit) break;
    if (c.area < min_area || c.outer.size() < 3) break;
    out.components.push_back(std::move(c));
  }

  out.mask = cv::Mat::zeros(binary.size(), CV_8U);
  std::vector<std::vector<cv::Point>> outers;
  for (const auto& c : out.components) outers.push_back(c.outer);
  cv::drawContours(out.mask, outers, -1, cv::Scalar(255), cv::FILLED);
  // Holes are restored from the input itself, so that their border pixels stay object pixels.
  cv::bitwise_and(out.mask, binary, out.mask);
  return out;
}

}  // namespace

Outline find_outline(const cv::Mat& bgr, const Params& params) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Mat edges;
  cv::Canny(grey, edges, params.canny_low, params.canny_high);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  if (params.dilate_iterations > 0) {
    cv::dilate(edges, edges, kernel, cv::Point(-1, -1), params.dilate_iterations);
  }

  // Only the external contours count (the paper keeps "only the external contour data").
  std::vector<std::vector<cv::Point>> external;
  cv::findContours(edges, external, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::Mat filled = cv::Mat::zeros(bgr.size(), CV_8U);
  cv::drawContours(filled, external, -1, cv::Scalar(255), cv::FILLED);

  // The dilated band reaches dilate_iterations px beyond the edge, and Canny's edge pixel itself is
  // the first backdrop pixel as often as the last object pixel (non-maximum suppression keeps one
  // of the two): erode by one more, so that the outline lies on the object's edge, its vertices
  // read the object's colour, and none of it lies on the backdrop. A background border keeps
  // erosion from treating the frame edge as object.
  cv::erode(filled, filled, kernel, cv::Point(-1, -1), params.dilate_iterations + 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  return components_of(filled, params);
}

std::vector<ObjectSummary> summarise_objects(const Outline& outline) {
  std::vector<ObjectSummary> out;
  for (const auto& c : outline.components) out.push_back({c.area, cv::boundingRect(c.outer)});
  return out;
}

Outline outline_from_mask(const cv::Mat& mask, const Params& params) {
  cv::Mat binary;
  cv::compare(mask, 0, binary, cv::CMP_GT);
  return components_of(binary, params);
}

}  // namespace shadescan
