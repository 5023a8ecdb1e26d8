#include "vertices.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace shadescan {
namespace {

std::vector<cv::Point> simplify(const std::vector<cv::Point>& ring, double epsilon) {
  std::vector<cv::Point> out;
  cv::approxPolyDP(ring, out, epsilon, /*closed=*/true);
  return out;
}

void add_ring(VertexSet& v, const std::vector<cv::Point>& ring) {
  const int first = static_cast<int>(v.points.size());
  const int n = static_cast<int>(ring.size());
  for (int i = 0; i < n; ++i) {
    v.points.emplace_back(static_cast<float>(ring[i].x), static_cast<float>(ring[i].y));
    v.segments.emplace_back(first + i, first + (i + 1) % n);
  }
}

}  // namespace

VertexSet generate_vertices(const Outline& outline, const Params& params) {
  struct Rings {
    std::vector<cv::Point> outer;
    std::vector<std::vector<cv::Point>> holes;
  };
  std::vector<Rings> simplified;
  VertexSet v;
  for (const auto& c : outline.components) {
    Rings r{simplify(c.outer, params.dp_epsilon), {}};
    if (r.outer.size() < 3) continue;
    for (const auto& h : c.holes) {
      auto s = simplify(h, params.dp_epsilon);
      if (s.size() >= 3) r.holes.push_back(std::move(s));
    }
    add_ring(v, r.outer);
    for (const auto& h : r.holes) add_ring(v, h);
    simplified.push_back(std::move(r));
  }
  v.ring_points = static_cast<int>(v.points.size());

  // The grid sits on multiples of grid_step in image coordinates, so that an object that does not
  // move keeps the same interior vertices from frame to frame.
  const int step = params.grid_step;
  const double clearance = step / 2.0;
  for (const auto& r : simplified) {
    const cv::Rect box = cv::boundingRect(r.outer);
    const int x0 = (box.x + step - 1) / step * step;
    const int y0 = (box.y + step - 1) / step * step;
    for (int y = y0; y < box.y + box.height; y += step) {
      const auto* row = outline.mask.ptr<unsigned char>(y);
      for (int x = x0; x < box.x + box.width; x += step) {
        // The mask is within dp_epsilon of the simplified rings and the clearance exceeds it in
        // practice, so a background pixel can be rejected before the exact polygon tests.
        if (row[x] == 0) continue;
        const cv::Point2f p(static_cast<float>(x), static_cast<float>(y));
        if (cv::pointPolygonTest(r.outer, p, true) < clearance) continue;
        const bool near_hole = std::any_of(r.holes.begin(), r.holes.end(), [&](const auto& h) {
          return cv::pointPolygonTest(h, p, true) > -clearance;
        });
        if (!near_hole) v.points.push_back(p);
      }
    }
  }
  return v;
}

}  // namespace shadescan
