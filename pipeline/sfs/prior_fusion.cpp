#include "pipeline/sfs/prior_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace shadescan {
namespace {

// Below kDisagree the shading's depth is not taken at all, from kAgree on wholly (before the
// light's discount). The smooth scenes' shading and silhouette correlate at 0.63-1.0; the scanned
// animals' at -0.3-0.86, worse under the kiosk's lamp. Under a measured light that is not the
// paper's the shading keeps a tenth of its share, or three quarters where the paints settled:
// a kiosk frame whose chromaticities no k fits within the tolerance is cut into the most paints
// allowed (the lamp's and the ambient's tints, JPEG's colour, pixels mixing two paints), and each
// piece's albedo, read off its own pixels and borders, carries errors the shading passes on
// (patches, lettered-dome and two-objects, shading alone 0.032-0.126 against the silhouette's
// 0.027-0.040, kiosk draws 0-3); the vase's frame settles at 4-5 paints, and its shading alone
// is 0.05-0.09 on three of those draws against the silhouette's 0.18. Chosen on the benchmark's
// kiosk (variant 0) and variant 1; see eval/README-eval.md for the figures on the captures held
// out. The tenth was a quarter, chosen with the piece's inflation as the prior; re-tried with the
// union of balls in it (inflation.hpp), 0.25 -> 0.1 took all 31 kiosk scenes 0.1566 -> 0.1559
// and 0.1574 -> 0.1566 over held-out draws 40-79 and 80-119 (chosen on 0-19).
// Even at 0 the shading would bring each object's height: the prior is scaled to its depth.
constexpr double kDisagree = 0.3;
constexpr double kAgree = 0.8;
constexpr double kMeasuredLightTrust = 0.1;
constexpr double kSettledPaintsTrust = 0.75;

double correlation(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  cv::Scalar mean_a, sd_a, mean_b, sd_b;
  cv::meanStdDev(a, mean_a, sd_a, mask);
  cv::meanStdDev(b, mean_b, sd_b, mask);
  if (sd_a[0] <= 0 || sd_b[0] <= 0) return 0;
  const cv::Mat da = a - mean_a[0], db = b - mean_b[0];
  return cv::mean(da.mul(db), mask)[0] / (sd_a[0] * sd_b[0]);
}

}  // namespace

double shading_share(double agreement, bool measured_light, bool paints_settled) {
  const double share = std::clamp((agreement - kDisagree) / (kAgree - kDisagree), 0.0, 1.0);
  if (!measured_light) return share;
  return (paints_settled ? kSettledPaintsTrust : kMeasuredLightTrust) * share;
}

double fuse_with_inflation(cv::Mat& depth, const cv::Mat& mask, const cv::Mat& inflated,
                           double scale, bool measured_light, bool paints_settled) {
  if (cv::countNonZero(mask) == 0) return 1;
  const cv::Mat prior = inflated * scale;
  const double share =
      shading_share(correlation(depth, prior, mask), measured_light, paints_settled);
  if (share >= 1) return share;
  cv::Mat parts;
  const int count = cv::connectedComponents(mask, parts, 8, CV_32S);
  std::vector<double> pp(static_cast<std::size_t>(count), 0), pd(pp);
  for (int y = 0; y < mask.rows; ++y) {
    const auto* part = parts.ptr<int>(y);
    const auto* p = prior.ptr<float>(y);
    const auto* d = depth.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (part[x] == 0) continue;
      pp[part[x]] += double(p[x]) * p[x];
      pd[part[x]] += double(p[x]) * d[x];
    }
  }
  for (int y = 0; y < mask.rows; ++y) {
    const auto* part = parts.ptr<int>(y);
    const auto* p = prior.ptr<float>(y);
    auto* d = depth.ptr<float>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (part[x] == 0) continue;
      const double k = pp[part[x]] > 0 ? pd[part[x]] / pp[part[x]] : 0;
      d[x] = static_cast<float>(share * d[x] + (1 - share) * k * p[x]);
    }
  }
  return share;
}

}  // namespace shadescan
