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
  // What the march reads of a pixel, side by side: one cache line instead of five.
  struct Pixel {
    float z = kFar;       // trial or final value
    float fixed = kFar;   // the final z of a settled pixel, +inf elsewhere
    float cost = 0;       // F times the grid spacing
    bool inside = false;  // inside the mask and not a seed
    bool open = false;    // solved for: inside the mask, not a seed, unsettled
  };
  std::vector<Pixel> px(static_cast<std::size_t>(W) * H);
  for (int y = 0; y < h; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* s = seeds.ptr<unsigned char>(y);
    const auto* f = speed.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y + 1) * W + (x + 1);
      px[i].cost = static_cast<float>(f[x] * spacing);
      if (s[x] != 0) {
        px[i].z = 0;
        px[i].fixed = 0;
      } else if (m[x] != 0) {
        px[i].open = true;
        px[i].inside = true;
      }
    }
  }

  // The upwind quadratic (z - a)^2 + (z - b)^2 = f^2 over the smaller settled neighbour of each
  // axis; where the two differ by more than f, only the smaller one is upwind. f is the mean of
  // the slope here and at the upwind neighbours (the trapezoid rule): the slope changes fastest
  // near a rim, where the value at one end alone underestimates the rise. A seed has no slope of
  // its own and lends the pixel's.
  auto solve = [&](std::size_t i) {
    const float here = px[i].cost;
    auto upwind = [&](std::size_t p, std::size_t q) {
      const Pixel& np = px[p];
      const Pixel& nq = px[q];
      const Pixel& n = np.fixed <= nq.fixed ? np : nq;
      return std::make_pair(static_cast<double>(n.fixed), n.inside ? n.cost : here);
    };
    const auto [a, slope_a] = upwind(i - 1, i + 1);
    const auto [b, slope_b] = upwind(i - W, i + W);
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

  TrialHeap trial(px.size());
  auto offer = [&](std::size_t i) {
    if (!px[i].open) return;
    const float v = static_cast<float>(solve(i));
    if (v < px[i].z) {
      px[i].z = v;
      trial.lowered(static_cast<std::uint32_t>(i), v);
    }
  };
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (!px[i].open) continue;
    if (px[i - 1].fixed == 0 || px[i + 1].fixed == 0 || px[i - W].fixed == 0 ||
        px[i + W].fixed == 0) {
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

  cv::Mat out(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    auto* row = out.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y + 1) * W + x + 1;
      row[x] = px[i].inside && !px[i].open ? px[i].z : 0.0f;
    }
  }
  return out;
}

}  // namespace shadescan
