#include "pipeline/sfs/eikonal.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "base/error.hpp"

namespace shadescan {
namespace {

// The trial set of fast marching: a 4-ary min-heap of pixels ordered by (z, index), each pixel
// entered once and moved up when its z is lowered (a std::priority_queue of stale duplicates,
// each comparison reading z through the index, was most of the solve's time). The pair is packed
// into one integer: for z >= 0 (+inf included) the bits of a float order as its value, so the
// comparison is one instruction. With the index in the key, ties pop in one order whatever the
// heap's shape: any exact priority queue settles the pixels in the same order.
class TrialHeap {
 public:
  explicit TrialHeap(std::size_t pixels) : slot_(pixels, kAbsent) {}

  bool empty() const { return heap_.empty(); }

  // Inserts pixel i with z, or moves it up after its z was lowered to z.
  void lowered(std::uint32_t i, float z) {
    const std::uint64_t key = (std::uint64_t{std::bit_cast<std::uint32_t>(z)} << 32) | i;
    std::size_t at = slot_[i];
    if (at == kAbsent) {
      at = heap_.size();
      heap_.push_back(key);
    }
    up(at, key);
  }

  std::uint32_t pop() {
    const auto top = static_cast<std::uint32_t>(heap_.front());
    slot_[top] = kAbsent;
    const std::uint64_t last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) down(last);
    return top;
  }

 private:
  static constexpr std::uint32_t kAbsent = std::numeric_limits<std::uint32_t>::max();

  void place(std::size_t at, std::uint64_t key) {
    heap_[at] = key;
    slot_[static_cast<std::uint32_t>(key)] = static_cast<std::uint32_t>(at);
  }
  void up(std::size_t at, std::uint64_t key) {
    while (at > 0) {
      const std::size_t parent = (at - 1) / 4;
      if (heap_[parent] <= key) break;
      place(at, heap_[parent]);
      at = parent;
    }
    place(at, key);
  }
  // The hole the popped minimum left is carried down to a leaf along the smaller child, and key
  // then moved up from there (Floyd's order): the comparisons on the way down are among the
  // children only, and without branches; the key, the heap's last, rarely rises far.
  void down(std::uint64_t key) {
    const std::size_t n = heap_.size();
    std::size_t at = 0;
    for (;;) {
      const std::size_t first = 4 * at + 1;
      if (first >= n) break;
      std::size_t best = first;
      if (first + 3 < n) {
        const std::uint64_t* c = &heap_[first];
        const std::size_t ab = c[1] < c[0] ? 1 : 0, cd = c[3] < c[2] ? 3 : 2;
        best = first + (c[cd] < c[ab] ? cd : ab);
      } else {
        for (std::size_t c = first + 1; c < n; ++c) {
          if (heap_[c] < heap_[best]) best = c;
        }
      }
      place(at, heap_[best]);
      at = best;
    }
    up(at, key);
  }

  std::vector<std::uint64_t> heap_;
  std::vector<std::uint32_t> slot_;
};

}  // namespace

namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();

// What the march reads of a pixel, side by side: one cache line instead of five.
struct Pixel {
  float z = kFar;       // trial or final value
  float fixed = kFar;   // the final z of a settled pixel, +inf elsewhere
  float cost = 0;       // F (times the grid spacing in the lamp-at-the-camera march)
  bool inside = false;  // inside the mask and not a seed
  bool open = false;    // solved for: inside the mask, not a seed, unsettled
};

// The pixels of a w x h grid with a one-pixel frame of walls around it, which spares every
// neighbour lookup a bounds check. seed_value(x, y) is what a seed is fixed at.
template <typename SeedValue>
std::vector<Pixel> grid(const cv::Mat& speed, const cv::Mat& mask, const cv::Mat& seeds,
                        double cost_scale, SeedValue seed_value) {
  if (speed.type() != CV_32F || mask.type() != CV_8U || seeds.type() != CV_8U ||
      speed.size() != mask.size() || seeds.size() != mask.size()) {
    throw Error(ErrorKind::usage,
                "fast_marching: speed must be CV_32F, mask and seeds CV_8U, all one size");
  }
  const int w = mask.cols, h = mask.rows, W = w + 2;
  std::vector<Pixel> px(static_cast<std::size_t>(W) * (h + 2));
  for (int y = 0; y < h; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* s = seeds.ptr<unsigned char>(y);
    const auto* f = speed.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      Pixel& p = px[static_cast<std::size_t>(y + 1) * W + (x + 1)];
      p.cost = static_cast<float>(f[x] * cost_scale);
      if (s[x] != 0) {
        p.z = p.fixed = seed_value(x, y);
      } else if (m[x] != 0) {
        p.open = true;
        p.inside = true;
      }
    }
  }
  return px;
}

// Settles every pixel a seed reaches, in increasing order of its value; solve(i) is the value
// pixel i takes from its settled neighbours.
template <typename Solve>
void march(std::vector<Pixel>& px, std::size_t W, Solve solve) {
  TrialHeap trial(px.size());
  // Inlined into the loop below by force: called four times a pixel, as a call it cost the
  // camera's march a tenth of its time.
  auto offer = [&](std::size_t i) __attribute__((always_inline)) {
    if (!px[i].open) return;
    const float v = static_cast<float>(solve(i));
    if (v < px[i].z) {
      px[i].z = v;
      trial.lowered(static_cast<std::uint32_t>(i), v);
    }
  };
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (!px[i].open) continue;
    if (px[i - 1].fixed < kFar || px[i + 1].fixed < kFar || px[i - W].fixed < kFar ||
        px[i + W].fixed < kFar) {
      offer(i);
    }
  }
  while (!trial.empty()) {
    const std::size_t i = trial.pop();
    px[i].open = false;
    px[i].fixed = px[i].z;
    offer(i - 1);
    offer(i + 1);
    offer(i - W);
    offer(i + W);
  }
}

// The settled value of every pixel inside, through value(settled, x, y); 0 elsewhere.
template <typename Value>
cv::Mat settled(const std::vector<Pixel>& px, cv::Size size, Value value) {
  const int W = size.width + 2;
  cv::Mat out(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    auto* row = out.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) {
      const Pixel& p = px[static_cast<std::size_t>(y + 1) * W + x + 1];
      row[x] = p.inside && !p.open ? value(p.z, x, y) : 0.0f;
    }
  }
  return out;
}

// The neighbour of i along one axis that the front came from: the settled one of the two with
// the smaller value (+inf when neither is settled), with its slope (a seed lends pixel i's) and
// on which side it lies (+1: before i, so that the value grows towards +x or +y).
struct Upwind {
  double value;
  double slope;
  int side;
};

Upwind upwind(const std::vector<Pixel>& px, std::size_t i, std::size_t step) {
  const Pixel& before = px[i - step];
  const Pixel& after = px[i + step];
  const bool first = before.fixed <= after.fixed;
  const Pixel& n = first ? before : after;
  return {static_cast<double>(n.fixed), n.inside ? n.cost : px[i].cost, first ? 1 : -1};
}

}  // namespace

cv::Mat fast_marching(const cv::Mat& speed, const cv::Mat& mask, const cv::Mat& seeds,
                      double spacing) {
  std::vector<Pixel> px = grid(speed, mask, seeds, spacing, [](int, int) { return 0.0f; });
  const std::size_t W = static_cast<std::size_t>(mask.cols) + 2;
  // The upwind quadratic (z - a)^2 + (z - b)^2 = f^2 over the smaller settled neighbour of each
  // axis; where the two differ by more than f, only the smaller one is upwind. f is the mean of
  // the slope here and at the upwind neighbours (the trapezoid rule): the slope changes fastest
  // near a rim, where the value at one end alone underestimates the rise. A seed has no slope of
  // its own and lends the pixel's.
  auto solve = [&](std::size_t i) {
    const float here = px[i].cost;
    const auto [a, slope_a, side_a] = upwind(px, i, 1);
    const auto [b, slope_b, side_b] = upwind(px, i, W);
    if (std::isinf(b) || (!std::isinf(a) && b - a >= 0.5 * (here + slope_a))) {
      return a + 0.5 * (here + slope_a);
    }
    if (std::isinf(a) || a - b >= 0.5 * (here + slope_b)) {
      return b + 0.5 * (here + slope_b);
    }
    const double f = 0.5 * here + 0.25 * (slope_a + slope_b);
    if (std::abs(a - b) >= f) return std::min(a, b) + f;
    return 0.5 * (a + b + std::sqrt(2 * f * f - (a - b) * (a - b)));
  };
  march(px, W, solve);
  return settled(px, mask.size(), [](float z, int, int) { return z; });
}

cv::Mat fast_marching_oblique(const cv::Mat& speed, const cv::Mat& mask, const cv::Mat& seeds,
                              const cv::Vec3d& light, double spacing, double max_slope) {
  const double lx = light[0], ly = light[1], lz = light[2];
  if (!(lz > 0.1) || std::abs(cv::norm(light) - 1) > 1e-6) {
    throw Error(ErrorKind::usage, "fast_marching_oblique: light must be a unit vector, l_z > 0.1");
  }
  // u = L . (x, y, z), in units of the grid's spacing until the end; shifted by `offset` so that
  // it is >= 0 everywhere, as the trial heap's keys must be. A seed is at z = 0.
  const double offset = std::abs(lx) * mask.cols + std::abs(ly) * mask.rows + 1;
  auto plane = [&](int x, int y) { return offset + lx * x + ly * y; };
  std::vector<Pixel> px =
      grid(speed, mask, seeds, 1.0, [&](int x, int y) { return static_cast<float>(plane(x, y)); });
  const std::size_t W = static_cast<std::size_t>(mask.cols) + 2;
  const double top = max_slope;  // the steepest rise of u per grid step

  // The rise of u per grid step along one axis, the front moving towards `side` (+1: +x or +y),
  // at a pixel of slope F = sqrt(1/S^2 - 1) whose normal has no component across the axis; s is
  // the lamp's component along the axis. From S = n . L with n = (sin t, 0, cos t) along the axis:
  // u' = sin(phi) / cos(t_L -+ phi), phi = acos S, which is F S / (c S + side s F S), c = the
  // lamp's cosine in that plane (cx, cy). Where the denominator vanishes the surface turns
  // edge-on to the camera.
  const double cx = std::sqrt(1 - lx * lx), cy = std::sqrt(1 - ly * ly);
  auto rise = [&](double f, double s, double c, int side) {
    const double shade = 1 / std::sqrt(1 + f * f), across = f * shade;  // S, sin(phi)
    const double den = c * shade + side * s * across;
    return den * top > across ? across / den : top;
  };
  // As in the camera's march, a neighbour is upwind only if the one-axis update from the other
  // does not reach its value. Both upwind: the shading equation in u (g = grad u, z = (u - l_x x -
  // l_y y) / l_z), S^2 (l_z^2 + (g_x - l_x)^2 + (g_y - l_y)^2) = (1 - l . g)^2, with g_x = side_a
  // (u - a) and g_y = side_b (u - b), is a quadratic in u. A root is kept if it is upwind of both
  // neighbours and faces the lamp (l . g <= 1), and no worse than the one-axis updates.
  auto solve = [&](std::size_t i) {
    const double here = px[i].cost;
    const Upwind ax = upwind(px, i, 1), ay = upwind(px, i, W);
    const double a = ax.value, b = ay.value;
    const double rise_a = std::isinf(a) ? 0 : rise(0.5 * (here + ax.slope), lx, cx, ax.side);
    const double rise_b = std::isinf(b) ? 0 : rise(0.5 * (here + ay.slope), ly, cy, ay.side);
    if (std::isinf(b) || (!std::isinf(a) && b - a >= rise_a)) return a + rise_a;
    if (std::isinf(a) || a - b >= rise_b) return b + rise_b;
    const double f = 0.5 * here + 0.25 * (ax.slope + ay.slope);
    const double s2 = 1 / (1 + f * f);  // S^2
    // g_x = p u + q, g_y = r u + t; 1 - l . g = m - k u.
    const double p = ax.side, q = -ax.side * a, r = ay.side, t = -ay.side * b;
    const double k = lx * p + ly * r, m = 1 - lx * q - ly * t;
    const double qx = q - lx, ty = t - ly;
    const double A = s2 * (p * p + r * r) - k * k;
    const double B = 2 * (s2 * (p * qx + r * ty) + k * m);
    const double C = s2 * (lz * lz + qx * qx + ty * ty) - m * m;
    double best = std::numeric_limits<double>::infinity();
    auto keep = [&](double u) {
      if (u >= std::max(a, b) && m - k * u >= 0) best = std::min(best, u);
    };
    if (std::abs(A) < 1e-12) {
      if (std::abs(B) > 1e-12) keep(-C / B);
    } else if (const double disc = B * B - 4 * A * C; disc >= 0) {
      const double root = std::sqrt(disc);
      keep((-B + root) / (2 * A));
      keep((-B - root) / (2 * A));
    }
    // A root beyond both one-axis updates is the quadratic's other branch, not a front.
    return std::min({best, a + rise(f, lx, cx, ax.side), b + rise(f, ly, cy, ay.side)});
  };
  // Nothing lies below the backdrop: z >= 0. u only grows away from the seeds, and towards the
  // lamp a face's u falls, so a flat face that reads a little brighter than l_z (noise, an
  // ambient share taken off a little too large, a highlight) seems turned to the lamp and the
  // front runs on below the face's plane: through the kiosk camera the sphere-on-plate's plate
  // sank 50-90 px on the lamp's side of the sphere (kiosk draws 0-19: 0.073 -> 0.046, held out
  // 40-79 and 80-119 0.084 -> 0.046 and 0.096 -> 0.056).
  // The backdrop's u at every pixel, looked up (two divisions to find x and y cost more than the
  // table's filling).
  std::vector<float> backdrop(px.size(), 0);
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      backdrop[static_cast<std::size_t>(y + 1) * W + x + 1] = static_cast<float>(plane(x, y));
    }
  }
  auto above_backdrop = [&](std::size_t i) {
    return std::max(solve(i), static_cast<double>(backdrop[i]));
  };
  march(px, W, above_backdrop);
  return settled(px, mask.size(), [&](float u, int x, int y) {
    return static_cast<float>((u - plane(x, y)) / lz * spacing);
  });
}

}  // namespace shadescan
