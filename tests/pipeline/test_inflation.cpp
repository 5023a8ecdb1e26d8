// The silhouette priors of sfs/inflation.hpp: each piece one round body, the union of inscribed
// balls against its definition, and what each gives a thin part beside a wide one.

#include "pipeline/sfs/inflation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pipeline/sfs/color_sfs.hpp"

namespace shadescan {
namespace {

TEST(BallInflation, IsTheHeightOfTheHighestInscribedBall) {
  // Blobs of random discs and a bar, clipped by the frame; every pixel against the definition,
  // max over inside q of sqrt(d(q)^2 - |p - q|^2).
  cv::RNG rng(11);
  for (int trial = 0; trial < 4; ++trial) {
    cv::Mat mask = cv::Mat::zeros(37 + trial, 53 - trial, CV_8U);
    for (int i = 0; i < 5; ++i)
      cv::circle(mask, {rng.uniform(0, mask.cols), rng.uniform(0, mask.rows)}, rng.uniform(2, 14),
                 cv::Scalar(255), cv::FILLED);
    cv::line(mask, {0, rng.uniform(0, mask.rows)}, {mask.cols - 1, rng.uniform(0, mask.rows)},
             cv::Scalar(255), 2);
    const cv::Mat inside = distance_inside(mask);
    const cv::Mat z = ball_inflation(mask, inside);
    for (int y = 0; y < mask.rows; ++y)
      for (int x = 0; x < mask.cols; ++x) {
        double best = 0;
        if (mask.at<unsigned char>(y, x))
          for (int qy = 0; qy < mask.rows; ++qy)
            for (int qx = 0; qx < mask.cols; ++qx) {
              if (!mask.at<unsigned char>(qy, qx)) continue;
              const double d = inside.at<float>(qy, qx);
              const double h2 = d * d - double(x - qx) * (x - qx) - double(y - qy) * (y - qy);
              best = std::max(best, h2);
            }
        ASSERT_NEAR(z.at<float>(y, x), std::sqrt(best), 1e-3 * (1 + std::sqrt(best)))
            << "trial " << trial << " at " << x << "," << y;
      }
  }
}

TEST(Inflation, ADiscComesOutAHemisphereUnderEitherPrior) {
  cv::Mat mask = cv::Mat::zeros(201, 241, CV_8U);
  cv::circle(mask, {120, 100}, 80, cv::Scalar(255), cv::FILLED);
  const cv::Mat inside = distance_inside(mask);
  const double r = 80.5;  // the distance transform's radius: to the first backdrop pixel
  for (const cv::Mat& z : {inflation(mask, inside), ball_inflation(mask, inside)}) {
    EXPECT_NEAR(z.at<float>(100, 120), r, 1.0);
    for (const int dx : {20, 40, 60, 75}) {
      const double truth = std::sqrt(r * r - double(dx) * dx);
      EXPECT_NEAR(z.at<float>(100, 120 + dx), truth, 0.03 * r) << dx;
    }
    EXPECT_EQ(z.at<float>(0, 0), 0.0f);
    EXPECT_EQ(z.at<float>(100, 230), 0.0f);
  }
}

TEST(BallInflation, ALegIsAsThickAsItIsWideBesideABelly) {
  // A belly of radius 60 with a leg 11 px wide, 100 px of it clear of the belly: the leg is a
  // cylinder of radius 5.5 under the balls, where the whole piece's inflation gives it the
  // belly's curvature.
  cv::Mat mask = cv::Mat::zeros(160, 260, CV_8U);
  cv::circle(mask, {80, 80}, 60, cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(130, 75, 110, 11), cv::Scalar(255), cv::FILLED);
  const cv::Mat inside = distance_inside(mask);
  const cv::Mat balls = ball_inflation(mask, inside);
  const cv::Mat piece = inflation(mask, inside);
  EXPECT_NEAR(balls.at<float>(80, 200), 6.0, 0.8);
  EXPECT_GT(balls.at<float>(80, 200), balls.at<float>(76, 200)) << "round across the leg";
  EXPECT_GT(piece.at<float>(80, 200), 25.0f);
  EXPECT_NEAR(balls.at<float>(80, 80), 60.5, 1.0);
  // The prior color-sfs fuses with is halfway between the two (its balls on a grid half as
  // fine, whose pixel is 2 px: within a third of that).
  const cv::Mat prior = silhouette_prior(mask, inside);
  for (const cv::Point p : {cv::Point(200, 80), cv::Point(80, 80), cv::Point(120, 50),
                            cv::Point(160, 78), cv::Point(235, 81)})
    EXPECT_NEAR(prior.at<float>(p), 0.5 * (balls.at<float>(p) + piece.at<float>(p)), 0.6) << p;
  EXPECT_EQ(prior.at<float>(20, 200), 0.0f) << "nothing off the mask";
}

}  // namespace
}  // namespace shadescan
