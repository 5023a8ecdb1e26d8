// The Tsai & Shah baseline on a shape it can handle.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pipeline/sfs/tsai_shah.hpp"

namespace shadescan {
namespace {

struct Hemisphere {
  cv::Mat brightness, mask, depth;
};

Hemisphere hemisphere(int size, double radius) {
  Hemisphere h{cv::Mat(size, size, CV_32F, cv::Scalar(1)), cv::Mat::zeros(size, size, CV_8U),
               cv::Mat::zeros(size, size, CV_32F)};
  const double c = (size - 1) / 2.0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double r2 = (x - c) * (x - c) + (y - c) * (y - c);
      if (r2 >= radius * radius) continue;
      const double z = std::sqrt(radius * radius - r2);
      h.mask.at<unsigned char>(y, x) = 255;
      h.depth.at<float>(y, x) = static_cast<float>(z);
      h.brightness.at<float>(y, x) = static_cast<float>(z / radius);  // n.l = z / R
    }
  }
  return h;
}

TEST(TsaiShah, RaisesAHemisphereAboveItsBackdrop) {
  const auto h = hemisphere(101, 40);
  const cv::Mat z = tsai_shah(h.brightness, h.mask, 100);
  double lo = 0, hi = 0;
  cv::minMaxLoc(z, &lo, &hi);
  EXPECT_TRUE(std::isfinite(lo) && std::isfinite(hi));
  EXPECT_EQ(cv::countNonZero((z != 0) & ~h.mask), 0);  // nothing outside the object
  // A poor baseline: its backward differences anchor only the upper and left rim, and with the
  // light at the camera the Newton step cannot choose a falling slope from a flat start (the
  // reflectance is symmetric in the sign of p and q), so only the upper left flank is right. That
  // flank rises steeply off the dark rim: true depth 8 px in is 24 px.
  EXPECT_GT(z.at<float>(50, 18), 10.0f);
  EXPECT_LT(z.at<float>(50, 18), 40.0f);
  EXPECT_FLOAT_EQ(z.at<float>(50, 18), z.at<float>(18, 50));  // p and q play the same role
}

TEST(TsaiShah, IterationsAreHonoured) {
  const auto h = hemisphere(101, 40);
  const cv::Mat one = tsai_shah(h.brightness, h.mask, 1);
  const cv::Mat many = tsai_shah(h.brightness, h.mask, 50);
  // One step moves a pixel by at most one unit.
  double hi = 0;
  cv::minMaxLoc(cv::abs(one), nullptr, &hi);
  EXPECT_LE(hi, 1.0 + 1e-6);
  EXPECT_GT(cv::norm(one, many, cv::NORM_INF), 5.0);
}

TEST(TsaiShah, AnEmptyMaskGivesZeros) {
  const cv::Mat z =
      tsai_shah(cv::Mat(20, 20, CV_32F, cv::Scalar(0.5)), cv::Mat::zeros(20, 20, CV_8U), 10);
  EXPECT_EQ(cv::countNonZero(z), 0);
}

}  // namespace
}  // namespace shadescan
