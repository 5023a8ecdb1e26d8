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
// Relative change of V one pixel further from a border within which its shading is steady, on a
// grid of single pixels: chosen on kiosk draws 0-19 from 0.03 / 0.06 / 0.1 / 0.15 / 0.2
// (eval/README-eval.md, "Borders read where their shading is steady").
constexpr float kSteadyShading = 0.1f;
constexpr double kFloor = 1.0 / 255;  // the least albedo an 8-bit picture can show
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
                                    const cv::Mat& soft, int pixel_mean) {
  const int k = static_cast<int>(materials.chroma.size());
  if (k == 0) return {};

  // log(V_p / V_q) for pixel pairs two apart across a border: the pixel between them may mix the
  // two paints in a real camera, so it is stepped over. Each border keeps all its pairs and,
  // apart, the steady ones: those whose V goes on within `steady_within` one pixel further out
  // on both sides, in the same paint. Only a border on a smooth surface has shading continuous
  // across it; where one part stands in front of another of the same paint, which the kiosk's
  // lamp and ambient light tint apart into two "paints" (a sphere on its plate), the border is
  // the front part's occluding rim, across which shading jumps, and its ratio is no albedo
  // ratio: taken, it put the plate's albedo at 1.11 against the sphere's 0.87 on a 1920x1080
  // frame of that one paint. A grid pixel that is the mean of pixel_mean x pixel_mean pixels
  // has pixel_mean times less noise, and the test is that much tighter: at 0.1 on such a grid
  // the border between that sphere's and plate's labels kept steady pairs that read 0.61.
  const float steady_within = kSteadyShading / static_cast<float>(std::max(1, pixel_mean));
  std::vector<std::vector<double>> ratios(static_cast<std::size_t>(k * k));
  std::vector<std::vector<double>> steady(ratios.size());
  constexpr int kStep = 2;
  auto add = [&](int a, float va, int b, float vb, bool is_steady) {
    if (b == a || vb < kDarkValue) return;
    // Stored as log(V_lo / V_hi) for lo < hi, so one list per unordered pair.
    const double r = std::log(static_cast<double>(va) / vb);
    const auto pair = static_cast<std::size_t>(a < b ? a * k + b : b * k + a);
    ratios[pair].push_back(a < b ? r : -r);
    if (is_steady) steady[pair].push_back(a < b ? r : -r);
  };
  // Pixel `at` of a row (mask m, values vs, labels ls) goes on from a side's V v and paint.
  auto goes_on = [steady_within](float v, int paint, const unsigned char* m, const float* vs,
                                 const unsigned char* ls, int at) {
    return m[at] != 0 && ls[at] == paint && std::abs(vs[at] - v) <= steady_within * v;
  };
  for (int y = 0; y < mask.rows; ++y) {
    const auto* m = mask.ptr<unsigned char>(y);
    const auto* v = value.ptr<float>(y);
    const auto* l = materials.label.ptr<unsigned char>(y);
    const bool has_below = y + kStep < mask.rows;
    const auto* m2 = has_below ? mask.ptr<unsigned char>(y + kStep) : nullptr;
    const auto* v2 = has_below ? value.ptr<float>(y + kStep) : nullptr;
    const auto* l2 = has_below ? materials.label.ptr<unsigned char>(y + kStep) : nullptr;
    // The rows one further out above and below, for a vertical pair's steadiness.
    const bool has_ends = has_below && y >= 1 && y + kStep + 1 < mask.rows;
    const auto* mu = has_ends ? mask.ptr<unsigned char>(y - 1) : nullptr;
    const auto* vu = has_ends ? value.ptr<float>(y - 1) : nullptr;
    const auto* lu = has_ends ? materials.label.ptr<unsigned char>(y - 1) : nullptr;
    const auto* md = has_ends ? mask.ptr<unsigned char>(y + kStep + 1) : nullptr;
    const auto* vd = has_ends ? value.ptr<float>(y + kStep + 1) : nullptr;
    const auto* ld = has_ends ? materials.label.ptr<unsigned char>(y + kStep + 1) : nullptr;
    for (int x = 0; x < mask.cols; ++x) {
      if (m[x] == 0 || v[x] < kDarkValue) continue;
      const int right = x + kStep;
      if (right < mask.cols && m[right] != 0 && l[right] != l[x]) {
        const bool is_steady = x >= 1 && right + 1 < mask.cols &&
                               goes_on(v[x], l[x], m, v, l, x - 1) &&
                               goes_on(v[right], l[right], m, v, l, right + 1);
        add(l[x], v[x], l[right], v[right], is_steady);
      }
      if (has_below && m2[x] != 0 && l2[x] != l[x]) {
        const bool is_steady =
            has_ends && goes_on(v[x], l[x], mu, vu, lu, x) && goes_on(v2[x], l2[x], md, vd, ld, x);
        add(l[x], v[x], l2[x], v2[x], is_steady);
      }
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
      // A border whose labels alternate pixel by pixel (two paints' chromaticities blurred
      // together) has few steady pairs: it is still a border, read from all of them.
      auto& steady_list = steady[static_cast<std::size_t>(a * k + b)];
      const double m = median_in_place(steady_list.size() >= kMinBorderPairs ? steady_list : list);
      const double w = static_cast<double>(list.size());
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
