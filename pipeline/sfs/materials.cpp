#include "pipeline/sfs/materials.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "pipeline/object_samples.hpp"
#include "pipeline/pixel_values.hpp"
#include "pipeline/seeded_rng.hpp"

namespace shadescan {
namespace {

// Below this V (of 255) an 8-bit colour has too few levels for its chromaticity to be a paint.
constexpr int kDarkValue = 40;

cv::Vec2f chromaticity(const cv::Vec3b& c) {
  // +1 per channel keeps black defined (it maps to grey) without moving real colours much.
  const float sum = static_cast<float>(c[0]) + c[1] + c[2] + 3.0f;
  return {(c[0] + 1.0f) / sum, (c[1] + 1.0f) / sum};
}

int nearest(const cv::Vec2f& p, const std::vector<cv::Vec2f>& centres) {
  int best = 0;
  float best_d = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const cv::Vec2f d = p - centres[i];
    const float dd = d.dot(d);
    if (dd < best_d) {
      best_d = dd;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<cv::Vec2f> sample_chroma(const cv::Mat& bgr, const cv::Mat& mask, int samples) {
  std::vector<cv::Vec2f> out;
  for (const cv::Point& q : object_sample_grid(mask, samples)) {
    const auto& p = bgr.at<cv::Vec3b>(q);
    if (hsv_value(p) >= kDarkValue / 255.0) out.push_back(chromaticity(p));
  }
  return out;
}

// The share of samples farther than `tolerance` from their centre, for the stopping rule.
double outlier_share(const cv::Mat& samples, const cv::Mat& labels, const cv::Mat& centres,
                     double tolerance) {
  int far = 0;
  for (int i = 0; i < samples.rows; ++i) {
    const cv::Vec2f d = samples.at<cv::Vec2f>(i) - centres.at<cv::Vec2f>(labels.at<int>(i));
    if (d.dot(d) > tolerance * tolerance) ++far;
  }
  return static_cast<double>(far) / std::max(1, samples.rows);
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

Clustering cluster(const cv::Mat& samples, int k, const MaterialOptions& options) {
  cv::Mat labels, found;
  {
    SeededRng seeded(options.seed);
    cv::kmeans(samples, k, labels,
               cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 1e-4),
               /*attempts=*/1, cv::KMEANS_PP_CENTERS, found);
  }
  const cv::Mat as_points = found.reshape(2, k);  // k x 2 floats -> k points
  return {{as_points.begin<cv::Vec2f>(), as_points.end<cv::Vec2f>()},
          outlier_share(samples, labels, as_points, options.tolerance)};
}

}  // namespace

Materials segment_materials(const cv::Mat& bgr, const cv::Mat& mask,
                            const MaterialOptions& options) {
  std::vector<cv::Vec2f> picked = sample_chroma(bgr, mask, options.samples);
  // An object that is dark all over still has one material.
  if (picked.empty()) picked.push_back({1.0f / 3, 1.0f / 3});
  const cv::Mat samples(static_cast<int>(picked.size()), 1, CV_32FC2, picked.data());

  std::vector<cv::Vec2f> preview;
  for (std::size_t i = 0; i < picked.size(); i += kPreviewStep) preview.push_back(picked[i]);
  const cv::Mat previewed(static_cast<int>(preview.size()), 1, CV_32FC2, preview.data());

  std::vector<cv::Vec2f> centres;
  const int max_k = std::min(options.max_materials, samples.rows);
  for (int k = 1; k <= max_k; ++k) {
    // The last k is taken whatever its share: no preview needed.
    if (options.preview && k < max_k && k <= previewed.rows &&
        cluster(previewed, k, options).outliers > kPreviewMargin * kStopShare)
      continue;
    Clustering full = cluster(samples, k, options);
    centres = std::move(full.centres);
    if (full.outliers <= kStopShare) break;
  }

  Materials out;
  out.chroma = centres;
  out.pixels.assign(centres.size(), 0);
  out.label = cv::Mat::zeros(mask.size(), CV_8U);
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* p = bgr.ptr<cv::Vec3b>(y);
    auto* l = out.label.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (m[x] == 0) continue;
      const int c = nearest(chromaticity(p[x]), centres);
      l[x] = static_cast<unsigned char>(c);
      ++out.pixels[c];
    }
  }
  return out;
}

}  // namespace shadescan
