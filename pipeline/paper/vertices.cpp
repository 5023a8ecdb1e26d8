#include "pipeline/paper/vertices.hpp"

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

// Ring segments bucketed by grid cell, so that the clearance test of a grid point looks only at
// the segments near it instead of the whole outline (linear in pixels, not pixels x outline).
class SegmentIndex {
 public:
  SegmentIndex(const cv::Rect& box, int cell, double reach) : box_(box), cell_(cell) {
    cols_ = box.width / cell + 1;
    rows_ = box.height / cell + 1;
    cells_.resize(static_cast<std::size_t>(cols_) * rows_);
    reach_ = reach;
  }
  void add(cv::Point2f a, cv::Point2f b) {
    const int id = static_cast<int>(segments_.size());
    segments_.push_back({a, b});
    const auto lo = cell_of(std::min(a.x, b.x) - reach_, std::min(a.y, b.y) - reach_);
    const auto hi = cell_of(std::max(a.x, b.x) + reach_, std::max(a.y, b.y) + reach_);
    for (int y = lo.y; y <= hi.y; ++y) {
      for (int x = lo.x; x <= hi.x; ++x) cells_[y * cols_ + x].push_back(id);
    }
  }
  // True when some segment passes closer than `reach` to p.
  bool near(cv::Point2f p) const {
    const auto c = cell_of(p.x, p.y);
    for (int id : cells_[c.y * cols_ + c.x]) {
      if (distance_squared(p, segments_[id].first, segments_[id].second) < reach_ * reach_) {
        return true;
      }
    }
    return false;
  }

 private:
  static double distance_squared(cv::Point2f p, cv::Point2f a, cv::Point2f b) {
    const cv::Point2f ab = b - a, ap = p - a;
    const double len2 = ab.dot(ab);
    const double t = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double dx = ap.x - t * ab.x, dy = ap.y - t * ab.y;
    return dx * dx + dy * dy;
  }
  cv::Point cell_of(double x, double y) const {
    return {std::clamp(static_cast<int>((x - box_.x) / cell_), 0, cols_ - 1),
            std::clamp(static_cast<int>((y - box_.y) / cell_), 0, rows_ - 1)};
  }

  cv::Rect box_;
  int cell_;
  int cols_ = 0, rows_ = 0;
  double reach_ = 0;
  std::vector<std::pair<cv::Point2f, cv::Point2f>> segments_;
  std::vector<std::vector<int>> cells_;
};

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
  // Away from every simplified ring by the clearance, a point is inside the simplified outline
  // exactly when it is on the mask, provided the mask cannot stray that far from the rings: it
  // strays by at most dp_epsilon (plus a pixel of rasterisation).
  const bool mask_decides = clearance > params.dp_epsilon + 1;
  for (const auto& r : simplified) {
    const cv::Rect box = cv::boundingRect(r.outer);
    SegmentIndex near_ring(box, step, clearance);
    auto index_ring = [&](const std::vector<cv::Point>& ring) {
      for (std::size_t i = 0; i < ring.size(); ++i) {
        near_ring.add(ring[i], ring[(i + 1) % ring.size()]);
      }
    };
    index_ring(r.outer);
    for (const auto& h : r.holes) index_ring(h);

    const int x0 = (box.x + step - 1) / step * step;
    const int y0 = (box.y + step - 1) / step * step;
    for (int y = y0; y < box.y + box.height; y += step) {
      const auto* row = outline.mask.ptr<unsigned char>(y);
      for (int x = x0; x < box.x + box.width; x += step) {
        if (row[x] == 0 && mask_decides) continue;
        const cv::Point2f p(static_cast<float>(x), static_cast<float>(y));
        if (near_ring.near(p)) continue;
        if (!mask_decides) {
          const bool inside = cv::pointPolygonTest(r.outer, p, false) > 0 &&
                              std::none_of(r.holes.begin(), r.holes.end(), [&](const auto& h) {
                                return cv::pointPolygonTest(h, p, false) >= 0;
                              });
          if (!inside) continue;
        }
        v.points.push_back(p);
      }
    }
  }
  return v;
}

}  // namespace shadescan
