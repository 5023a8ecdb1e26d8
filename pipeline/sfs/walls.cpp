#include "pipeline/sfs/walls.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace shadescan {
namespace {

// The silhouette of a smooth closed body is an occluding rim all round; the rims' test also finds
// no rim where a rim lies in the lamp's attached shadow, on a patch of another paint, or under
// JPEG's blocks. Those runs are short or follow the body's curves. On the benchmark's kiosk draws
// 0-19 the vase's mouth and foot are runs of 75-130 grid px, 10-18 % of its outline, bowing by
// 0-3 px (at most 2.5 % of their length); the runs of the scanned animals and of the domes that
// reach a tenth of their outline bow by 3-20 px (6-26 %: a camel's flank in the attached shadow, an
// arc of a dome).
constexpr double kLeastRimShare = 0.5;
constexpr double kLeastWallShare = 0.1;
constexpr double kMostBow = 0.03;

bool on_frame_edge(cv::Point p, cv::Size size) {
  return p.x == 0 || p.y == 0 || p.x == size.width - 1 || p.y == size.height - 1;
}

// A rim pixel: the rims' test seeded a pixel beside it (or the pixel itself, at the frame's edge).
bool seeded_beside(cv::Point p, const cv::Mat& seeds) {
  if (seeds.at<unsigned char>(p) != 0) return true;
  const cv::Point around[] = {{p.x - 1, p.y}, {p.x + 1, p.y}, {p.x, p.y - 1}, {p.x, p.y + 1}};
  for (const cv::Point& q : around) {
    if (q.x >= 0 && q.y >= 0 && q.x < seeds.cols && q.y < seeds.rows &&
        seeds.at<unsigned char>(q) != 0) {
      return true;
    }
  }
  return false;
}

// The farthest pixel of line[first .. first + length) (indices modulo its size) from the chord
// joining its two ends.
double bow(const std::vector<cv::Point>& line, int first, int length) {
  const int n = static_cast<int>(line.size());
  const cv::Point2d a = line[first % n], b = line[(first + length - 1) % n];
  const cv::Point2d chord = b - a;
  const double span = cv::norm(chord);
  if (span < 1) return length;  // out and back along a spike: no wall
  double farthest = 0;
  for (int j = 0; j < length; ++j) {
    const cv::Point2d q = cv::Point2d(line[(first + j) % n]) - a;
    farthest = std::max(farthest, std::abs(q.x * chord.y - q.y * chord.x) / span);
  }
  return farthest;
}

void mark_walls(const std::vector<cv::Point>& line, const cv::Mat& seeds, cv::Mat& walls) {
  const int n = static_cast<int>(line.size());
  // 0: a candidate (no rim beside it), 1: a rim, 2: on the frame's edge (ends a run, no rim).
  std::vector<unsigned char> kind(static_cast<std::size_t>(n));
  int rims = 0;
  for (int i = 0; i < n; ++i) {
    kind[i] = seeded_beside(line[i], seeds) ? 1 : on_frame_edge(line[i], seeds.size()) ? 2 : 0;
    rims += kind[i] == 1;
  }
  if (rims == 0 || rims < kLeastRimShare * n) return;
  // The runs of candidates, the outline closed on itself: start after a pixel that ends one.
  int start = 0;
  while (kind[start] == 0) ++start;
  int run = 0;
  for (int k = 1; k <= n; ++k) {
    const int i = (start + k) % n;
    if (kind[i] == 0) {
      ++run;
      continue;
    }
    const int first = start + k - run;
    if (run >= kLeastWallShare * n && bow(line, first, run) <= kMostBow * run) {
      for (int j = 0; j < run; ++j) walls.at<unsigned char>(line[(first + j) % n]) = 255;
    }
    run = 0;
  }
}

}  // namespace

cv::Mat straight_walls(const cv::Mat& mask, const cv::Mat& seeds) {
  CV_Assert(mask.type() == CV_8U && seeds.type() == CV_8U && seeds.size() == mask.size());
  cv::Mat walls = cv::Mat::zeros(mask.size(), CV_8U);
  std::vector<std::vector<cv::Point>> outlines;
  cv::findContours(mask, outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const auto& line : outlines) mark_walls(line, seeds, walls);
  return walls;
}

cv::Mat distance_past_walls(const cv::Mat& mask, const cv::Mat& walls, const cv::Mat& inside_by) {
  if (cv::countNonZero(walls) == 0) return inside_by;
  // Every pixel outside nearest to an inside pixel is an 8-neighbour of a border pixel. The
  // distance is measured from those beside a border pixel that is no wall, so that without a
  // wall it is the distance to the outline itself, and from none beside a wall, not even at the
  // wall's end: the pixel round a corner beside the rim would be 19 px from a can's end 21 px
  // from its rims. All of them lie within the mask's bounding box grown by one, and so does every
  // distance asked for: the transform runs there alone (beyond the frame's edge no pixel is
  // outside, here as in distance_inside()).
  const cv::Rect box = (cv::boundingRect(mask) + cv::Size(2, 2) - cv::Point(1, 1)) &
                       cv::Rect(0, 0, mask.cols, mask.rows);
  const cv::Mat m = mask(box);
  cv::Mat near_object, near_wall, from_box;
  cv::dilate(m, near_object, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::dilate(walls(box), near_wall, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
             cv::Scalar(0));
  const cv::Mat from = ~(near_object & ~m & ~near_wall);
  cv::distanceTransform(from, from_box, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  from_box.setTo(0, m == 0);
  cv::Mat out = cv::Mat::zeros(mask.size(), CV_32F);
  from_box.copyTo(out(box));
  return out;
}

}  // namespace shadescan
