#include "pipeline/sfs/albedo.hpp"

#include "base/order_statistics.hpp"
#include "base/union_find.hpp"
#include "pipeline/sfs/soft_silhouette.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

namespace shadescan {
namespace {

// V (0..1) below which a ratio is mostly 8-bit rounding.
constexpr float kDarkValue = 0.06f;
constexpr std::size_t kMinBorderPairs = 10;  // fewer and a border's ratio is not trusted
constexpr double kFloor = 1.0 / 255;         // the least albedo an 8-bit picture can show
// px, Gaussian sigma; the mask's own blur (the weights' sum) is the light's too.
constexpr double kPercentileSmoothing = kSoftSilhouetteSigma;

double percentile_of(std::vector<double>& v, double percentile) {
  if (v.empty()) return 1.0;
  const auto at = static_cast<std::ptrdiff_t>(std::clamp(percentile / 100.0, 0.0, 1.0) *
                                              static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + at, v.end());
  return v[static_cast<std::size_t>(at)];
}

}  // namespace

std::vector<double> material_albedo(const cv::Mat& value, const cv::Mat& mask,
                                    const Materials& materials, double percentile,
                                    const cv::Mat& soft) {
  const int k = static_cast<int>(materials.chroma.size());
  if (k == 0) return {};

  // log(V_p / V_q) for pixel pairs two apart across a border: the pixel between them may mix the
  // two paints in a real camera, so it is stepped over.
  std::vector<std::vector<double>> ratios(static_cast<std::size_t>(k * k));
  constexpr int kStep = 2;
  auto add = [&](int a, float va, int b, float vb) {
    if (b == a || vb < kDarkValue) return;
    // Stored as log(V_lo / V_hi) for lo < hi, so one list per unordered pair.
    const double r = std::log(static_cast<double>(va) / vb);
    if (a < b)
      ratios[static_cast<std::size_t>(a * k + b)].push_back(r);
    else
      ratios[static_cast<std::size_t>(b * k + a)].push_back(-r);
  };
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* v = value.ptr<float>(y);
    const auto* l = materials.label.ptr<unsigned char>(y);
    const bool has_below = y + kStep < mask.rows;
    const auto* m2 = has_below ? mask.ptr<unsigned char>(y + kStep) : nullptr;
    const auto* v2 = has_below ? value.ptr<float>(y + kStep) : nullptr;
    const auto* l2 = has_below ? materials.label.ptr<unsigned char>(y + kStep) : nullptr;
    for (int x = 0; x < mask.cols; ++x) {
      if (m[x] == 0 || v[x] < kDarkValue) continue;
      if (x + kStep < mask.cols && m[x + kStep] != 0) add(l[x], v[x], l[x + kStep], v[x + kStep]);
      if (has_below && m2[x] != 0) add(l[x], v[x], l2[x], v2[x]);
    }
  }

  // Least squares on x = log(albedo): x_a - x_b = median ratio, weighted by sqrt(pairs); a weak
  // pull towards 0 fixes the free offset of each group (rescaled below anyway).
  UnionFind groups(k);
  const auto find = [&](int g) { return groups.find(g); };
  cv::Mat A = cv::Mat::zeros(k, k, CV_64F), rhs = cv::Mat::zeros(k, 1, CV_64F);
  for (int c = 0; c < k; ++c) A.at<double>(c, c) += 1e-6;
  for (int a = 0; a < k; ++a) {
    for (int b = a + 1; b < k; ++b) {
      auto& list = ratios[static_cast<std::size_t>(a * k + b)];
      if (list.size() < kMinBorderPairs) continue;
      const double m = median_in_place(list), w = static_cast<double>(list.size());
      // Normal equations of w (x_a - x_b - m)^2.
      A.at<double>(a, a) += w;
      A.at<double>(b, b) += w;
      A.at<double>(a, b) -= w;
      A.at<double>(b, a) -= w;
      rhs.at<double>(a) += w * m;
      rhs.at<double>(b) -= w * m;
      groups.unite(a, b);
    }
  }
  cv::Mat x;
  cv::solve(A, rhs, x, cv::DECOMP_SVD);

  // Scale each group so that its brightest shading is 1. The percentile is read off S smoothed
  // over the object (S, unlike V, is continuous across paint borders once x is right): on raw
  // pixels noise lifts a high percentile, which would tilt every face that truly faces the light
  // (noise of 2 levels on a plate at 204 reads as S = 0.98, a slope of 0.2).
  // exp once per material, not once per pixel (it was a third of this stage's time).
  std::vector<double> relative(static_cast<std::size_t>(k));
  for (int c = 0; c < k; ++c) relative[static_cast<std::size_t>(c)] = std::exp(x.at<double>(c));
  cv::Mat raw(value.size(), CV_32F, cv::Scalar(0));
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* v = value.ptr<float>(y);
    const auto* l = materials.label.ptr<unsigned char>(y);
    auto* out = raw.ptr<float>(y);
    for (int x0 = 0; x0 < mask.cols; ++x0) {
      if (m[x0] != 0) out[x0] = static_cast<float>(v[x0] / relative[l[x0]]);
    }
  }
  cv::Mat weighted;
  cv::GaussianBlur(raw, weighted, {0, 0}, kPercentileSmoothing);
  const cv::Mat cover = soft.empty() ? soft_silhouette(mask) : soft;
  const cv::Mat smooth = weighted / cv::max(cover, 1e-6);
  std::vector<std::vector<double>> shading(static_cast<std::size_t>(k));
  const int stride = std::max(1, static_cast<int>(std::sqrt(cv::countNonZero(mask) / 20000.0)));
  for (int y = 0; y < mask.rows; y += stride) {
    for (int x0 = 0; x0 < mask.cols; x0 += stride) {
      if (mask.at<unsigned char>(y, x0) == 0) continue;
      const int c = materials.label.at<unsigned char>(y, x0);
      shading[static_cast<std::size_t>(find(c))].push_back(smooth.at<float>(y, x0));
    }
  }
  std::vector<double> albedo(static_cast<std::size_t>(k));
  for (int c = 0; c < k; ++c) {
    const double top = percentile_of(shading[static_cast<std::size_t>(find(c))], percentile);
    albedo[static_cast<std::size_t>(c)] =
        std::max(kFloor, relative[static_cast<std::size_t>(c)] * top);
  }
  return albedo;
}

}  // namespace shadescan
