#include "pipeline/paper/cutting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "base/union_find.hpp"
#include "pipeline/kmeans.hpp"
#include "pipeline/object_samples.hpp"
#include "pipeline/pixel_values.hpp"
#include "pipeline/seeded_rng.hpp"

namespace shadescan {
namespace {

double intensity_of(const cv::Vec3f& bgr, IntensityKind kind) {
  return kind == IntensityKind::value ? hsv_value(bgr) : rgb_gray(bgr);
}

}  // namespace

Clusters cluster_colors(const cv::Mat& bgr, const cv::Mat& mask,
                        const std::vector<cv::Vec3b>& vertex_colors, const Params& params,
                        IntensityKind kind) {
  const std::vector<cv::Point> grid = object_sample_grid(mask, params.kmeans_samples);
  std::vector<cv::Vec3f> picked;
  picked.reserve(grid.size() + static_cast<std::size_t>(params.kmeans_k));
  for (const cv::Point& q : grid) {
    const auto& p = bgr.at<cv::Vec3b>(q);
    picked.emplace_back(p[0], p[1], p[2]);
  }
  // A tiny object may have fewer grid samples than clusters: its vertex colours fill in.
  for (const auto& c : vertex_colors) {
    if (static_cast<int>(picked.size()) >= params.kmeans_k) break;
    picked.emplace_back(c[0], c[1], c[2]);
  }
  const cv::Mat samples(static_cast<int>(picked.size()), 3, CV_32F, picked.data());

  const int k = std::min(params.kmeans_k, samples.rows);
  Clusters out;
  out.label.assign(vertex_colors.size(), 0);
  if (k < 1) return out;

  KmeansResult found;
  {
    SeededRng seeded(params.kmeans_seed);
    found = kmeans_pp(samples.ptr<float>(), samples.rows, 3, k, 10, 1.0, cv::theRNG());
  }
  auto centre = [&](int c) { return cv::Vec3f(&found.centres[3 * static_cast<std::size_t>(c)]); };

  std::vector<int> size(k, 0);
  std::vector<double> sum(k, 0);
  for (int i = 0; i < samples.rows; ++i) {
    const int l = found.labels[static_cast<std::size_t>(i)];
    ++size[l];
    sum[l] += intensity_of(samples.at<cv::Vec3f>(i), kind) * params.depth_scale;
  }
  std::vector<double> mean(k);
  for (int c = 0; c < k; ++c) {
    mean[c] = size[c] > 0 ? sum[c] / size[c] : intensity_of(centre(c), kind) * params.depth_scale;
  }

  // Rank 0 = darkest ... k-1 = brightest.
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return mean[a] < mean[b]; });
  std::vector<int> rank_of(k);
  for (int r = 0; r < k; ++r) {
    rank_of[order[r]] = r;
    out.sizes.push_back(size[order[r]]);
    out.mean_intensity.push_back(mean[order[r]]);
  }

  for (std::size_t v = 0; v < vertex_colors.size(); ++v) {
    const cv::Vec3f c(vertex_colors[v][0], vertex_colors[v][1], vertex_colors[v][2]);
    double best = std::numeric_limits<double>::max();
    for (int i = 0; i < k; ++i) {
      const double d = cv::norm(c - centre(i), cv::NORM_L2SQR);
      if (d < best) {
        best = d;
        out.label[v] = rank_of[i];
      }
    }
  }
  return out;
}

double cutting_delta(const std::vector<std::pair<int, int>>& edges,
                     const std::vector<double>& depth, const std::vector<int>& label,
                     int brightest) {
  double sum = 0;
  int pairs = 0;
  for (const auto& [a, b] : edges) {
    // Eq. (2) counts only pairs across clusters: B-C and D-E in Fig. 14, not A-B or C-D.
    if ((label[a] == brightest) == (label[b] == brightest)) continue;
    sum += std::abs(depth[a] - depth[b]);
    ++pairs;
  }
  return pairs > 0 ? sum / pairs : 0;
}

std::vector<double> cutting_delta_local(const std::vector<std::pair<int, int>>& edges,
                                        const std::vector<double>& depth,
                                        const std::vector<int>& label, int brightest) {
  const int n = static_cast<int>(depth.size());
  UnionFind regions(n);
  for (const auto& [a, b] : edges) {
    if (label[a] == brightest && label[b] == brightest) regions.unite(a, b);
  }
  std::vector<double> sum(static_cast<std::size_t>(n), 0);
  std::vector<int> pairs(static_cast<std::size_t>(n), 0);
  for (const auto& [a, b] : edges) {
    if ((label[a] == brightest) == (label[b] == brightest)) continue;
    const int region = regions.find(label[a] == brightest ? a : b);
    sum[region] += std::abs(depth[a] - depth[b]);
    ++pairs[region];
  }
  std::vector<double> delta(static_cast<std::size_t>(n), 0);
  for (int v = 0; v < n; ++v) {
    if (label[v] != brightest) continue;
    const int region = regions.find(v);
    if (pairs[region] > 0) delta[v] = sum[region] / pairs[region];
  }
  return delta;
}

void lower_cluster(std::vector<double>& depth, const std::vector<int>& label, int brightest,
                   double delta) {
  for (std::size_t v = 0; v < depth.size(); ++v) {
    if (label[v] == brightest) depth[v] -= delta;
  }
}

}  // namespace shadescan
