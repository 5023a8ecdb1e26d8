#include "pipeline/sfs/materials.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "pipeline/kmeans.hpp"
#include "pipeline/object_samples.hpp"
#include "pipeline/pixel_values.hpp"
#include "pipeline/seeded_rng.hpp"

namespace shadescan {
namespace {

// Below this V (of 255) an 8-bit colour has too few levels for its chromaticity to be a paint.
constexpr int kDarkValue = 40;

std::vector<cv::Vec2f> sample_chroma(const cv::Mat& bgr, const cv::Mat& mask, int samples) {
  std::vector<cv::Vec2f> out;
  for (const cv::Point& q : object_sample_grid(mask, samples)) {
    const auto& p = bgr.at<cv::Vec3b>(q);
    if (hsv_value(p) >= kDarkValue / 255.0) out.push_back(chromaticity(p));
  }
  return out;
}

// The share of samples farther than `tolerance` from their centre, for the stopping rule.
double outlier_share(const std::vector<cv::Vec2f>& samples, const KmeansResult& clusters,
                     double tolerance) {
  int far = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const float* c = &clusters.centres[2 * static_cast<std::size_t>(clusters.labels[i])];
    const cv::Vec2f d = samples[i] - cv::Vec2f(c[0], c[1]);
    if (d.dot(d) > tolerance * tolerance) ++far;
  }
  return static_cast<double>(far) / std::max<std::size_t>(1, samples.size());
}

// The stopping rule: at most this share of the samples farther than the tolerance from their
// centre.
constexpr double kStopShare = 0.005;
// A k whose share on every kPreviewStep-th sample is above kPreviewMargin times kStopShare is
// not tried on all of them. On a camera's frame the share never falls to kStopShare (the
// shading's tint, JPEG's colour and the mixed pixels along paint borders and the outline leave
// 3-14 % out) and every k up to the most is run: 8 runs of k-means on the 4 k samples took 9 of
// a kiosk frame's 29 ms. Run on a quarter first, the k that clearly fail cost a quarter. A k the
// full set would pass and the preview fails by that margin (the preview's own centres missing
// what the full run finds) would change the answer: on the benchmark, none (every figure of
// every scene, clean and six kiosk draws, is the same).
constexpr int kPreviewStep = 4;
constexpr double kPreviewMargin = 4;

struct Clustering {
  std::vector<cv::Vec2f> centres;
  double outliers = 0;  // the share of samples farther than the tolerance from their centre
};

Clustering cluster(const std::vector<cv::Vec2f>& samples, int k, const MaterialOptions& options) {
  KmeansResult found;
  {
    SeededRng seeded(options.seed);
    found =
        kmeans_pp(&samples[0][0], static_cast<int>(samples.size()), 2, k, 30, 1e-4, cv::theRNG());
  }
  Clustering out;
  out.outliers = outlier_share(samples, found, options.tolerance);
  for (int c = 0; c < k; ++c)
    out.centres.emplace_back(found.centres[2 * c], found.centres[2 * c + 1]);
  return out;
}

}  // namespace

Materials segment_materials(const cv::Mat& bgr, const cv::Mat& mask,
                            const MaterialOptions& options) {
  std::vector<cv::Vec2f> picked = sample_chroma(bgr, mask, options.samples);
  // An object that is dark all over still has one material.
  if (picked.empty()) picked.push_back({1.0f / 3, 1.0f / 3});
  std::vector<cv::Vec2f> preview;
  for (std::size_t i = 0; i < picked.size(); i += kPreviewStep) preview.push_back(picked[i]);

  std::vector<cv::Vec2f> centres;
  bool settled = false;
  const int max_k = std::min(options.max_materials, static_cast<int>(picked.size()));
  for (int k = 1; k <= max_k; ++k) {
    // The last k is taken whatever its share: no preview needed.
    if (options.preview && k < max_k && k <= static_cast<int>(preview.size()) &&
        cluster(preview, k, options).outliers > kPreviewMargin * kStopShare)
      continue;
    Clustering full = cluster(picked, k, options);
    centres = std::move(full.centres);
    if (full.outliers <= kStopShare) {
      settled = true;
      break;
    }
  }

  Materials out;
  out.chroma = centres;
  out.settled = settled;
  out.pixels.assign(centres.size(), 0);
  out.label = cv::Mat::zeros(mask.size(), CV_8U);
  // Row by row, every pixel's chromaticity, then their nearest centres in one pass: loops that
  // vectorise (a pixel at a time, the centres' search took 2-3 ms of a 1080p frame).
  std::vector<float> bs(static_cast<std::size_t>(mask.cols)), gs(bs.size());
  std::vector<int> nearest(bs.size());
  const cv::Rect box = cv::boundingRect(mask);
  for (int y = box.y; y < box.y + box.height; ++y) {
    const auto* m = mask.ptr<unsigned char>(y) + box.x;
    const auto* p = bgr.ptr<cv::Vec3b>(y) + box.x;
    auto* l = out.label.ptr<unsigned char>(y) + box.x;
    for (int x = 0; x < box.width; ++x) {
      const cv::Vec2f c = chromaticity(p[x]);
      bs[x] = c[0];
      gs[x] = c[1];
    }
    nearest_centres(bs.data(), gs.data(), box.width, &centres[0][0],
                    static_cast<int>(centres.size()), nearest.data());
    for (int x = 0; x < box.width; ++x) {
      if (m[x] == 0) continue;
      l[x] = static_cast<unsigned char>(nearest[x]);
      ++out.pixels[nearest[x]];
    }
  }
  return out;
}

Materials split_by_object(const Materials& materials, const cv::Mat& mask) {
  cv::Mat part;
  const int parts = cv::connectedComponents(mask, part, 8, CV_32S) - 1;
  const int k = static_cast<int>(materials.chroma.size());
  if (parts <= 1 || k * parts > 255) return materials;
  Materials out;
  out.settled = materials.settled;
  for (int o = 0; o < parts; ++o) {
    out.chroma.insert(out.chroma.end(), materials.chroma.begin(), materials.chroma.end());
  }
  out.pixels.assign(out.chroma.size(), 0);
  out.label = cv::Mat::zeros(mask.size(), CV_8U);
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* l = materials.label.ptr<unsigned char>(y);
    const auto* p = part.ptr<int>(y);
    auto* to = out.label.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (m[x] == 0) continue;
      const int label = (p[x] - 1) * k + l[x];
      to[x] = static_cast<unsigned char>(label);
      ++out.pixels[static_cast<std::size_t>(label)];
    }
  }
  return out;
}

std::vector<double> mean_over_objects(const std::vector<double>& albedo, const Materials& split,
                                      std::size_t k) {
  if (albedo.size() == k) return albedo;
  std::vector<double> sum(k, 0), count(k, 0);
  for (std::size_t i = 0; i < albedo.size(); ++i) {
    sum[i % k] += albedo[i] * split.pixels[i];
    count[i % k] += split.pixels[i];
  }
  std::vector<double> out(k);
  for (std::size_t c = 0; c < k; ++c) out[c] = count[c] > 0 ? sum[c] / count[c] : albedo[c];
  return out;
}

}  // namespace shadescan
