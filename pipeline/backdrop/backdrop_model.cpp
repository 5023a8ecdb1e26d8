#include "pipeline/backdrop/backdrop_model.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "base/order_statistics.hpp"

namespace shadescan {
namespace {

struct Sample {
  float x, y;  // in -1..1
  float brightness;
  cv::Vec2f chroma;
  int bin;  // which stretch of the border
};

constexpr int bins_per_side = 14;

int band_of(cv::Size size) {
  return std::max(4, static_cast<int>(0.03 * std::min(size.width, size.height)));
}

// The 3x3 mean at (row, col), the frame's edge repeated: what object_pixels classifies.
cv::Vec3f mean3(const cv::Mat& bgr, int row, int col) {
  cv::Vec3f sum(0, 0, 0);
  for (int dy = -1; dy <= 1; ++dy) {
    const auto* p = bgr.ptr<cv::Vec3b>(std::clamp(row + dy, 0, bgr.rows - 1));
    for (int dx = -1; dx <= 1; ++dx) {
      const cv::Vec3b& q = p[std::clamp(col + dx, 0, bgr.cols - 1)];
      sum += cv::Vec3f(q[0], q[1], q[2]);
    }
  }
  return sum / 9.0f;
}

// Every other pixel of the border band (its 3x3 mean, or the pixel itself when `smooth` is
// false), each with the stretch of the border it lies on: the sides are cut into bins_per_side
// stretches each, clockwise from the top left.
std::vector<Sample> border_samples(const cv::Mat& bgr, bool smooth) {
  const int band = band_of(bgr.size());
  const int w = bgr.cols, h = bgr.rows;
  const float sx = 2.0f / std::max(1, w - 1), sy = 2.0f / std::max(1, h - 1);
  std::vector<Sample> out;
  for (int row = 0; row < h; row += 2) {
    const auto* p = bgr.ptr<cv::Vec3b>(row);
    const bool edge_row = row < band || row >= h - band;
    for (int col = 0; col < w; col += (edge_row ? 2 : 1)) {
      if (!edge_row && col >= band && col < w - band) col = w - band;
      const cv::Vec3f c =
          smooth ? mean3(bgr, row, col) : cv::Vec3f(p[col][0], p[col][1], p[col][2]);
      const float s = c[0] + c[1] + c[2];
      int bin = 0;
      if (row < band) {
        bin = col * bins_per_side / w;
      } else if (col >= w - band) {
        bin = bins_per_side + row * bins_per_side / h;
      } else if (row >= h - band) {
        bin = 2 * bins_per_side + (w - 1 - col) * bins_per_side / w;
      } else {
        bin = 3 * bins_per_side + (h - 1 - row) * bins_per_side / h;
      }
      out.push_back({col * sx - 1, row * sy - 1, s / 3,
                     s > 0 ? cv::Vec2f(c[0] / s, c[1] / s) : cv::Vec2f(1 / 3.0f, 1 / 3.0f), bin});
    }
  }
  return out;
}

float percentile(std::vector<float> v, double q) {
  if (v.empty()) return 0;
  auto at = v.begin() + static_cast<std::ptrdiff_t>(q * (v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

cv::Vec<double, 6> terms(double x, double y) { return {1, x, y, x * x, x * y, y * y}; }

// A stretch of the border summed up: where it is, how bright its lit part is (the 75th
// percentile: a shadow or a highlight covering part of it moves it little) and its colour.
struct Bin {
  double x = 0, y = 0;
  float brightness = 0;
  cv::Vec2f chroma;
  int count = 0;
};

}  // namespace

// The fit runs on stretches of the border, not pixels: a shadow lying across the border darkens
// whole stretches, which are dropped when well below the surface (a shadow only ever darkens),
// as are stretches of another colour (an object crossing the border). The first round fits the
// brighter 60 % of the stretches only, so that a large shadow cannot pull it down.
BackdropModel backdrop_from_border(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3 && bgr.cols >= 16 && bgr.rows >= 16);
  // Measured on the 3x3 mean object_pixels classifies, so that the spreads are those it sees.
  const std::vector<Sample> samples = border_samples(bgr, true);
  std::vector<Bin> bins(4 * bins_per_side);
  {
    std::vector<std::vector<float>> value(bins.size()), cb(bins.size()), cg(bins.size());
    for (const Sample& s : samples) {
      Bin& b = bins[static_cast<std::size_t>(s.bin)];
      b.x += s.x;
      b.y += s.y;
      ++b.count;
      value[s.bin].push_back(s.brightness);
      cb[s.bin].push_back(s.chroma[0]);
      cg[s.bin].push_back(s.chroma[1]);
    }
    for (std::size_t i = 0; i < bins.size(); ++i) {
      if (bins[i].count == 0) continue;
      bins[i].x /= bins[i].count;
      bins[i].y /= bins[i].count;
      bins[i].brightness = percentile(value[i], 0.75);
      bins[i].chroma = {median_in_place(cb[i]), median_in_place(cg[i])};
    }
  }
  std::vector<float> all_values;
  for (const Bin& b : bins)
    if (b.count > 0) all_values.push_back(b.brightness);
  const float start = percentile(all_values, 0.4);
  std::vector<char> keep(bins.size());
  for (std::size_t i = 0; i < bins.size(); ++i)
    keep[i] = bins[i].count > 0 && bins[i].brightness >= start;

  BackdropModel m;
  cv::Vec<double, 6> coef(start, 0, 0, 0, 0, 0);
  std::vector<char> fitted_on = keep;
  for (int round = 0; round < 6; ++round) {
    std::vector<float> b, g;
    cv::Matx<double, 6, 6> ata = cv::Matx<double, 6, 6>::zeros();
    cv::Vec<double, 6> atb(0, 0, 0, 0, 0, 0);
    for (std::size_t i = 0; i < bins.size(); ++i) {
      if (!keep[i]) continue;
      b.push_back(bins[i].chroma[0]);
      g.push_back(bins[i].chroma[1]);
      const auto t = terms(bins[i].x, bins[i].y);
      ata += t * t.t();
      atb += t * double(bins[i].brightness);
    }
    if (b.size() < 8) {  // the border is mostly object: keep what the last round fitted on
      keep.swap(fitted_on);
      break;
    }
    std::copy(keep.begin(), keep.end(), fitted_on.begin());
    m.chroma = {median_in_place(b), median_in_place(g)};
    cv::Mat solution;
    cv::solve(cv::Mat(ata), cv::Mat(atb), solution, cv::DECOMP_SVD);
    for (int k = 0; k < 6; ++k) coef[k] = solution.at<double>(k);
    std::vector<float> off;
    for (std::size_t i = 0; i < bins.size(); ++i)
      if (keep[i]) off.push_back(float(cv::norm(bins[i].chroma - m.chroma)));
    const float chroma_limit = std::max(0.01f, 4 * 1.4826f * median_in_place(off));
    for (std::size_t i = 0; i < bins.size(); ++i) {
      if (bins[i].count == 0) continue;
      const double fit = std::max(1.0, coef.dot(terms(bins[i].x, bins[i].y)));
      const double relative = (bins[i].brightness - fit) / fit;
      keep[i] = relative > -0.06 && relative < 0.25 &&
                cv::norm(bins[i].chroma - m.chroma) <= chroma_limit;
    }
  }
  // The pixel-level spread about the surface, in the stretches kept: texture, noise, JPEG.
  std::vector<float> residual, chroma_off;
  for (const Sample& s : samples) {
    if (!keep[static_cast<std::size_t>(s.bin)]) continue;
    residual.push_back(std::abs(s.brightness - float(coef.dot(terms(s.x, s.y)))));
    chroma_off.push_back(float(cv::norm(s.chroma - m.chroma)));
  }
  m.noise = 1.4826f * median_in_place(residual);
  m.chroma_noise = 1.4826f * median_in_place(chroma_off);
  m.brightness.create(bgr.size(), CV_32F);
  const double sx = 2.0 / std::max(1, bgr.cols - 1), sy = 2.0 / std::max(1, bgr.rows - 1);
  for (int row = 0; row < bgr.rows; ++row) {
    auto* out = m.brightness.ptr<float>(row);
    const double y = row * sy - 1;
    // The surface along a row is a quadratic in x: evaluated by its three coefficients.
    const double c0 = coef[0] + coef[2] * y + coef[5] * y * y, c1 = coef[1] + coef[4] * y;
    for (int col = 0; col < bgr.cols; ++col) {
      const double x = col * sx - 1;
      out[col] = static_cast<float>(std::max(1.0, c0 + c1 * x + coef[3] * x * x));
    }
  }
  return m;
}

BackdropModel backdrop_from_reference(const cv::Mat& reference, const cv::Mat& frame) {
  CV_Assert(reference.type() == CV_8UC3 && reference.size() == frame.size());
  cv::Mat smooth;
  cv::GaussianBlur(reference, smooth, {0, 0}, 2);
  BackdropModel m;
  cv::Mat f;
  smooth.convertTo(f, CV_32FC3);
  std::vector<cv::Mat> ch;
  cv::split(f, ch);
  const cv::Mat sum = ch[0] + ch[1] + ch[2] + 1e-3f;
  m.brightness = sum / 3;
  cv::Mat b = ch[0] / sum, g = ch[1] / sum;
  cv::merge(std::vector<cv::Mat>{b, g}, m.chroma_map);
  const cv::Scalar mean_chroma = cv::mean(m.chroma_map);
  m.chroma = {float(mean_chroma[0]), float(mean_chroma[1])};
  // Exposure may have moved since the reference: the border's median ratio rescales it.
  const std::vector<Sample> now = border_samples(frame, false);
  std::vector<float> ratio;
  const float sx = 2.0f / std::max(1, frame.cols - 1), sy = 2.0f / std::max(1, frame.rows - 1);
  for (const Sample& s : now) {
    const int col = static_cast<int>(std::lround((s.x + 1) / sx));
    const int row = static_cast<int>(std::lround((s.y + 1) / sy));
    const float ref = m.brightness.at<float>(row, col);
    if (ref > 1) ratio.push_back(s.brightness / ref);
  }
  const float gain = ratio.empty() ? 1.0f : median_in_place(ratio);
  if (gain > 0.2f && gain < 5.0f) m.brightness *= gain;
  // The reference's own noise, from the residual of the smoothing, in grey levels.
  cv::Mat grey, grey_smooth, diff;
  cv::cvtColor(reference, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(smooth, grey_smooth, cv::COLOR_BGR2GRAY);
  cv::absdiff(grey, grey_smooth, diff);
  m.noise = static_cast<float>(1.25 * cv::mean(diff)[0]);
  // And of its chromaticity: the raw reference's about the smoothed one, a third of it left
  // after the 3x3 mean object_pixels takes of the frame.
  cv::Mat raw;
  reference.convertTo(raw, CV_32FC3);
  std::vector<cv::Mat> rc;
  cv::split(raw, rc);
  const cv::Mat raw_sum = rc[0] + rc[1] + rc[2] + 1e-3f;
  const cv::Mat off = cv::abs(rc[0] / raw_sum - b) + cv::abs(rc[1] / raw_sum - g);
  m.chroma_noise = static_cast<float>(1.25 * cv::mean(off)[0] / 2 / 3);
  return m;
}

}  // namespace shadescan
