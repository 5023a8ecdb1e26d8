#include "pipeline/kmeans.hpp"

#include <algorithm>
#include <array>
#include <cfloat>
#include <limits>
#include <string>
#include <utility>

#include "base/error.hpp"

namespace shadescan {
namespace {

// The points one coordinate per array, so that a pass over them is a loop over floats.
template <int D>
using Columns = std::array<const float*, D>;

// The squared distance as OpenCV's hal::normL2Sqr_ sums it below four coordinates: in float, the
// coordinates in order. The order matters: every comparison, and so every label, rests on it.
template <int D>
float distance2(const Columns<D>& x, int i, const float* c) {
  const float t0 = x[0][i] - c[0];
  float s = t0 * t0;
  for (int j = 1; j < D; ++j) {
    const float t = x[j][i] - c[j];
    s += t * t;
  }
  return s;
}

// k-means++ seeding as cv::kmeans does it (generateCentersPP, three trials per centre): the
// first centre a uniform draw, each next one the best of three draws weighted by the squared
// distance to the centres so far, "best" the least sum of those distances after it.
template <int D>
void seed_centres(const Columns<D>& x, int n, int k, cv::RNG& rng, float* centres) {
  constexpr int kTrials = 3;
  std::vector<float> buffer(static_cast<std::size_t>(n) * 3);
  float* dist = buffer.data();
  float* best_dist = dist + n;
  float* trial_dist = best_dist + n;
  std::vector<int> chosen(static_cast<std::size_t>(k));
  chosen[0] = static_cast<int>(static_cast<unsigned>(rng) % static_cast<unsigned>(n));
  auto point = [&](int i) {
    std::array<float, D> p;
    for (int j = 0; j < D; ++j) p[j] = x[j][i];
    return p;
  };
  double sum = 0;
  {
    const auto c = point(chosen[0]);
    for (int i = 0; i < n; ++i) {
      dist[i] = distance2<D>(x, i, c.data());
      sum += dist[i];
    }
  }
  for (int c = 1; c < k; ++c) {
    double best_sum = DBL_MAX;
    int best = -1;
    for (int t = 0; t < kTrials; ++t) {
      double p = static_cast<double>(rng) * sum;
      int candidate = 0;
      for (; candidate < n - 1; ++candidate) {
        p -= dist[candidate];
        if (p <= 0) break;
      }
      const auto q = point(candidate);
      for (int i = 0; i < n; ++i) trial_dist[i] = std::min(distance2<D>(x, i, q.data()), dist[i]);
      // OpenCV's sum, eight floats added in float and then to the double (CV_ENABLE_UNROLLED).
      double s = 0;
      int i = 0;
      for (; i + 7 < n; i += 8) {
        s += trial_dist[i] + trial_dist[i + 1] + trial_dist[i + 2] + trial_dist[i + 3] +
             trial_dist[i + 4] + trial_dist[i + 5] + trial_dist[i + 6] + trial_dist[i + 7];
      }
      for (; i < n; ++i) s += trial_dist[i];
      if (s < best_sum) {
        best_sum = s;
        best = candidate;
        std::swap(best_dist, trial_dist);
      }
    }
    if (best < 0) throw Error(ErrorKind::usage, "kmeans_pp: the points hold NaN or huge values");
    chosen[static_cast<std::size_t>(c)] = best;
    sum = best_sum;
    std::swap(dist, best_dist);
  }
  for (int c = 0; c < k; ++c) {
    for (int j = 0; j < D; ++j) centres[c * D + j] = x[j][chosen[static_cast<std::size_t>(c)]];
  }
}

// Each point's nearest centre, the first of equals. The centres are the outer loop so that the
// inner one, over the points, vectorises.
template <int D>
void assign(const Columns<D>& x, int n, int k, const float* centres, float* __restrict best,
            int* __restrict label) {
  // +inf, not FLT_MAX: OpenCV starts from DBL_MAX, which every finite float distance is below.
  std::fill(best, best + n, std::numeric_limits<float>::infinity());
  for (int c = 0; c < k; ++c) {
    const float* centre = centres + c * D;
    for (int i = 0; i < n; ++i) {
      const float d = distance2<D>(x, i, centre);
      // As masks, not branches: GCC 12 vectorises no select of a float and an int together.
      const int closer = -static_cast<int>(d < best[i]);
      best[i] = std::min(best[i], d);
      label[i] = (label[i] & ~closer) | (c & closer);
    }
  }
}

// The centres as the means of their points, a cluster left empty given the farthest point of the
// largest one; returns the largest squared shift of a centre (cv::kmeans's iteration step).
template <int D>
double update_centres(const Columns<D>& x, int n, int k, std::vector<int>& labels,
                      const float* old_centres, float* centres) {
  std::fill(centres, centres + k * D, 0.0f);
  std::vector<int> count(static_cast<std::size_t>(k), 0);
  for (int i = 0; i < n; ++i) {
    float* centre = centres + labels[i] * D;
    for (int j = 0; j < D; ++j) centre[j] += x[j][i];
    ++count[static_cast<std::size_t>(labels[i])];
  }
  for (int c = 0; c < k; ++c) {
    if (count[static_cast<std::size_t>(c)] != 0) continue;
    int largest = 0;
    for (int c1 = 1; c1 < k; ++c1) {
      if (count[static_cast<std::size_t>(largest)] < count[static_cast<std::size_t>(c1)])
        largest = c1;
    }
    float* base = centres + largest * D;
    std::array<float, D> mean;
    const float scale = 1.f / static_cast<float>(count[static_cast<std::size_t>(largest)]);
    for (int j = 0; j < D; ++j) mean[j] = base[j] * scale;
    double farthest_d = 0;
    int farthest = -1;
    for (int i = 0; i < n; ++i) {
      if (labels[i] != largest) continue;
      const double d = distance2<D>(x, i, mean.data());
      if (farthest_d <= d) {
        farthest_d = d;
        farthest = i;
      }
    }
    --count[static_cast<std::size_t>(largest)];
    ++count[static_cast<std::size_t>(c)];
    labels[farthest] = c;
    float* centre = centres + c * D;
    for (int j = 0; j < D; ++j) {
      base[j] -= x[j][farthest];
      centre[j] += x[j][farthest];
    }
  }
  double shift = 0;
  for (int c = 0; c < k; ++c) {
    float* centre = centres + c * D;
    const float scale = 1.f / static_cast<float>(count[static_cast<std::size_t>(c)]);
    double d = 0;
    for (int j = 0; j < D; ++j) {
      centre[j] *= scale;
      const double t = centre[j] - old_centres[c * D + j];
      d += t * t;
    }
    shift = std::max(shift, d);
  }
  return shift;
}

template <int D>
KmeansResult run(const float* points, int n, int k, int max_iterations, double epsilon,
                 cv::RNG& rng) {
  std::vector<float> columns(static_cast<std::size_t>(n) * D);
  Columns<D> x;
  for (int j = 0; j < D; ++j) {
    float* column = columns.data() + static_cast<std::size_t>(j) * n;
    for (int i = 0; i < n; ++i) column[i] = points[i * D + j];
    x[j] = column;
  }
  // cv::kmeans's reading of its criteria.
  const double eps2 = std::max(epsilon, 0.0) * std::max(epsilon, 0.0);
  int iterations = std::min(std::max(max_iterations, 2), 100);
  if (k == 1) iterations = 2;

  std::vector<float> centres(static_cast<std::size_t>(k) * D), old(centres.size());
  std::vector<int> labels(static_cast<std::size_t>(n), 0);
  std::vector<float> nearest(static_cast<std::size_t>(n));
  for (int iter = 0;;) {
    double shift = DBL_MAX;
    std::swap(centres, old);
    if (iter == 0) {
      seed_centres<D>(x, n, k, rng, centres.data());
    } else {
      shift = update_centres<D>(x, n, k, labels, old.data(), centres.data());
    }
    // The last step keeps the labels the centres were computed from (OpenCV: "don't re-assign
    // labels to avoid creation of empty clusters").
    if (++iter == iterations || shift <= eps2) break;
    assign<D>(x, n, k, centres.data(), nearest.data(), labels.data());
  }
  return {std::move(labels), std::move(centres)};
}

}  // namespace

void nearest_centres(const float* xs, const float* ys, int n, const float* centres, int k,
                     int* labels) {
  // In chunks that stay in the cache, with no allocation.
  constexpr int kChunk = 512;
  std::array<float, kChunk> nearest;
  for (int at = 0; at < n; at += kChunk) {
    assign<2>({xs + at, ys + at}, std::min(kChunk, n - at), k, centres, nearest.data(),
              labels + at);
  }
}

KmeansResult kmeans_pp(const float* points, int n, int dims, int k, int max_iterations,
                       double epsilon, cv::RNG& rng) {
  if (k < 1 || k > n) {
    throw Error(ErrorKind::usage, "kmeans_pp: " + std::to_string(k) + " clusters of " +
                                      std::to_string(n) + " points");
  }
  switch (dims) {
    case 2:
      return run<2>(points, n, k, max_iterations, epsilon, rng);
    case 3:
      return run<3>(points, n, k, max_iterations, epsilon, rng);
    default:
      throw Error(ErrorKind::usage, "kmeans_pp: points of 2 or 3 coordinates only");
  }
}

}  // namespace shadescan
