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
  // Sifts key down from the root, into the hole the popped minimum left.
  void down(std::uint64_t key) {
    const std::size_t n = heap_.size();
    std::size_t at = 0;
    for (;;) {
      const std::size_t first = 4 * at + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t end = std::min(first + 4, n);
      for (std::size_t c = first + 1; c < end; ++c) {
        if (heap_[c] < heap_[best]) best = c;
      }
      if (key <= heap_[best]) break;
      place(at, heap_[best]);
      at = best;
    }
    place(at, key);
  }

  std::vector<std::uint64_t> heap_;
  std::vector<std::uint32_t> slot_;
};

}  // namespace

cv::Mat fast_marching(const cv::Mat& speed, const cv::Mat& mask, const cv::Mat& seeds,
                      double spacing) {
  if (speed.type() != CV_32F || mask.type() != CV_8U || seeds.type() != CV_8U ||
      speed.size() != mask.size() || seeds.size() != mask.size()) {
    throw Error(ErrorKind::usage,
                "fast_marching: speed must be CV_32F, mask and seeds CV_8U, all one size");
  }
  const int w = mask.cols, h = mask.rows;
  constexpr float kFar = std::numeric_limits<float>::infinity();
  // A one-pixel frame of walls around the image spares every neighbour lookup a bounds check.
  const int W = w + 2, H = h + 2;
  std::vector<float> z(static_cast<std::size_t>(W) * H, kFar);  // trial or final value
  std::vector<float> fixed(z.size(), kFar);  // the final z of settled pixels, +inf elsewhere
  std::vector<char> open(z.size(), 0);       // solved for: inside the mask, not a seed, unsettled
  std::vector<char> inside(z.size(), 0);     // inside the mask and not a seed
  std::vector<float> cost(z.size(), 0.0f);   // F times the grid spacing
  for (int y = 0; y < h; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* s = seeds.ptr<unsigned char>(y);
    const auto* f = speed.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y + 1) * W + (x + 1);
      cost[i] = static_cast<float>(f[x] * spacing);
      if (s[x] != 0) {
        z[i] = 0;
        fixed[i] = 0;
      } else if (m[x] != 0) {
        open[i] = 1;
        inside[i] = 1;
      }
    }
  }

  // The upwind quadratic (z - a)^2 + (z - b)^2 = f^2 over the smaller settled neighbour of each
  // axis; where the two differ by more than f, only the smaller one is upwind. f is the mean of
  // the slope here and at the upwind neighbours (the trapezoid rule): the slope changes fastest
  // near a rim, where the value at one end alone underestimates the rise. A seed has no slope of
  // its own and lends the pixel's.
  auto solve = [&](std::size_t i) {
    auto upwind = [&](std::size_t p, std::size_t q) {
      const double zp = fixed[p], zq = fixed[q];
      return zp <= zq ? std::make_pair(zp, p) : std::make_pair(zq, q);
    };
    const auto [a, ia] = upwind(i - 1, i + 1);
    const auto [b, ib] = upwind(i - W, i + W);
    auto slope_at = [&](std::size_t j) { return inside[j] ? cost[j] : cost[i]; };
    if (std::isinf(b) || (!std::isinf(a) && b - a >= 0.5 * (cost[i] + slope_at(ia)))) {
      return a + 0.5 * (cost[i] + slope_at(ia));
    }
    if (std::isinf(a) || a - b >= 0.5 * (cost[i] + slope_at(ib))) {
      return b + 0.5 * (cost[i] + slope_at(ib));
    }
    const double f = 0.5 * cost[i] + 0.25 * (slope_at(ia) + slope_at(ib));
    if (std::abs(a - b) >= f) return std::min(a, b) + f;
    return 0.5 * (a + b + std::sqrt(2 * f * f - (a - b) * (a - b)));
  };

  TrialHeap trial(z.size());
  auto offer = [&](std::size_t i) {
    if (!open[i]) return;
    const float v = static_cast<float>(solve(i));
    if (v < z[i]) {
      z[i] = v;
      trial.lowered(static_cast<std::uint32_t>(i), v);
    }
  };
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (!open[i]) continue;
    if (fixed[i - 1] == 0 || fixed[i + 1] == 0 || fixed[i - W] == 0 || fixed[i + W] == 0) {
      offer(i);
    }
  }
  while (!trial.empty()) {
    const std::size_t i = trial.pop();
    open[i] = 0;
    fixed[i] = z[i];
    offer(i - 1);
    offer(i + 1);
    offer(i - W);
    offer(i + W);
  }

  cv::Mat out(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    auto* row = out.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y + 1) * W + x + 1;
      row[x] = inside[i] && !open[i] ? z[i] : 0.0f;
    }
  }
  return out;
}

}  // namespace shadescan
