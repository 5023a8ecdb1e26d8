// Fast marching against surfaces whose solution is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "pipeline/sfs/eikonal.hpp"

namespace shadescan {
namespace {

cv::Mat outside_of(const cv::Mat& mask) { return mask == 0; }

TEST(FastMarching, UnitSpeedGivesTheDistanceToTheSilhouette) {
  cv::Mat mask = cv::Mat::zeros(201, 201, CV_8U);
  cv::circle(mask, {100, 100}, 80, cv::Scalar(255), cv::FILLED);
  const cv::Mat speed(mask.size(), CV_32F, cv::Scalar(1));
  const cv::Mat z = fast_marching(speed, mask, outside_of(mask));
  // First-order fast marching overestimates the Euclidean distance by a few percent at most.
  EXPECT_NEAR(z.at<float>(100, 100), 81.0, 81.0 * 0.04);
  EXPECT_NEAR(z.at<float>(100, 60), 41.0, 41.0 * 0.06);
  EXPECT_EQ(z.at<float>(0, 0), 0.0f);
}

TEST(FastMarching, RecoversAHemisphereFromItsSlope) {
  // z = sqrt(R^2 - r^2): |grad z| = r / z.
  const double R = 90;
  cv::Mat mask = cv::Mat::zeros(201, 201, CV_8U);
  cv::Mat speed(mask.size(), CV_32F, cv::Scalar(0));
  for (int y = 0; y < 201; ++y) {
    for (int x = 0; x < 201; ++x) {
      const double r2 = (x - 100.0) * (x - 100.0) + (y - 100.0) * (y - 100.0);
      if (r2 < R * R) {
        mask.at<unsigned char>(y, x) = 255;
        speed.at<float>(y, x) = static_cast<float>(std::sqrt(r2) / std::sqrt(R * R - r2));
      }
    }
  }
  const cv::Mat z = fast_marching(speed, mask, outside_of(mask));
  // The first step off the silhouette, where the slope is infinite, is short by up to half of
  // sqrt(2 R) px: a near-constant offset, which is why the shape is checked on differences.
  EXPECT_NEAR(z.at<float>(100, 100), R, R * 0.1);
  const double relief = z.at<float>(100, 100) - z.at<float>(100, 145);
  EXPECT_NEAR(relief, R - std::sqrt(R * R - 45 * 45), 0.5);
  const double flank = z.at<float>(100, 145) - z.at<float>(100, 180);
  EXPECT_NEAR(flank, std::sqrt(R * R - 45 * 45) - std::sqrt(R * R - 80 * 80), 2.0);
}

TEST(FastMarching, WallsDoNotSeedAndSeedsNeedNotSurround) {
  // A strip seeded on its left end only: z grows across the whole strip.
  cv::Mat mask = cv::Mat::zeros(20, 120, CV_8U);
  mask(cv::Rect(10, 5, 100, 10)).setTo(255);
  cv::Mat seeds = cv::Mat::zeros(mask.size(), CV_8U);
  seeds(cv::Rect(9, 5, 1, 10)).setTo(255);
  const cv::Mat speed(mask.size(), CV_32F, cv::Scalar(0.5));
  const cv::Mat z = fast_marching(speed, mask, seeds);
  EXPECT_NEAR(z.at<float>(10, 10), 0.5, 1e-4);
  EXPECT_NEAR(z.at<float>(10, 109), 50.0, 1e-3);
}

TEST(FastMarching, EqualValuesSettleInOneOrderWhateverTheFront) {
  // A square seeded all round at one speed: every ring of the front is a tie of equal values, and
  // the answer must still be the same on every run and symmetric under a transpose, as the tie
  // breaking (by index) does not favour an axis once the solution is settled.
  cv::Mat mask = cv::Mat::zeros(41, 41, CV_8U);
  mask(cv::Rect(1, 1, 39, 39)).setTo(255);
  const cv::Mat speed(mask.size(), CV_32F, cv::Scalar(1));
  const cv::Mat z = fast_marching(speed, mask, outside_of(mask));
  const cv::Mat again = fast_marching(speed, mask, outside_of(mask));
  EXPECT_EQ(cv::countNonZero(z != again), 0);
  EXPECT_EQ(cv::countNonZero(z != z.t()), 0);
  EXPECT_NEAR(z.at<float>(20, 20), 20.0, 20.0 * 0.1);
}

TEST(FastMarching, UnreachedPixelsAreZeroNotInfinite) {
  cv::Mat mask = cv::Mat::zeros(30, 30, CV_8U);
  mask(cv::Rect(5, 5, 20, 20)).setTo(255);
  const cv::Mat z = fast_marching(cv::Mat(mask.size(), CV_32F, cv::Scalar(3)), mask,
                                  cv::Mat::zeros(mask.size(), CV_8U));
  EXPECT_EQ(cv::countNonZero(z != 0), 0);
  double lo = 0, hi = 0;
  cv::minMaxLoc(z, &lo, &hi);
  EXPECT_TRUE(std::isfinite(lo) && std::isfinite(hi));
}

TEST(FastMarching, RefusesMismatchedInputs) {
  const cv::Mat mask = cv::Mat::zeros(10, 10, CV_8U);
  EXPECT_THROW(fast_marching(cv::Mat::zeros(10, 11, CV_32F), mask, mask), Error);
  EXPECT_THROW(fast_marching(cv::Mat::zeros(10, 10, CV_64F), mask, mask), Error);
}

}  // namespace
}  // namespace shadescan
