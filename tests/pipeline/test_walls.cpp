// The straight walls of sfs/walls.hpp: a can lying on the backdrop has its flat ends as walls,
// and its silhouette prior, measured past them, is the can itself up to its ends; an arc, an
// outline that is mostly no rim, and the frame's edge give no wall.

#include "pipeline/sfs/walls.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pipeline/sfs/color_sfs.hpp"
#include "pipeline/sfs/inflation.hpp"

namespace shadescan {
namespace {

// The rims' seeds of a body whose outline is a rim on the rows above and below `box` and nothing
// else: the pixels just outside its long sides.
cv::Mat seeds_above_and_below(cv::Size size, cv::Rect box) {
  cv::Mat seeds = cv::Mat::zeros(size, CV_8U);
  for (int x = box.x; x < box.x + box.width; ++x) {
    if (box.y > 0) seeds.at<unsigned char>(box.y - 1, x) = 255;
    if (box.y + box.height < size.height) seeds.at<unsigned char>(box.y + box.height, x) = 255;
  }
  return seeds;
}

TEST(StraightWalls, ACanLyingDownHasItsEndsAsWallsAndThePriorIsTheCan) {
  const cv::Size size(160, 80);
  const cv::Rect can(30, 20, 100, 41);  // lying along x, radius 20.5 across
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  mask(can).setTo(255);
  const cv::Mat walls = straight_walls(mask, seeds_above_and_below(size, can));
  // The two ends but their corners (rims, seeded above or below).
  EXPECT_EQ(cv::countNonZero(walls), 2 * (can.height - 2));
  const int left = can.x, right = can.x + can.width - 1, middle = can.y + can.height / 2;
  EXPECT_EQ(walls.at<unsigned char>(middle, left), 255);
  EXPECT_EQ(walls.at<unsigned char>(middle, right), 255);
  EXPECT_EQ(walls.at<unsigned char>(can.y, can.x + 50), 0);
  EXPECT_EQ(cv::countNonZero(walls(cv::Rect(left + 1, 0, can.width - 2, size.height))), 0);

  const cv::Mat inside = distance_inside(mask);
  const cv::Mat from_rims = distance_past_walls(mask, walls, inside);
  // At an end's middle as far from the outline as at the can's middle: half its width.
  EXPECT_NEAR(from_rims.at<float>(middle, left), 21, 0.5);
  EXPECT_NEAR(from_rims.at<float>(middle, can.x + 50), 21, 0.5);
  EXPECT_FLOAT_EQ(inside.at<float>(middle, left), 1);
  // On the long sides, as before.
  EXPECT_FLOAT_EQ(from_rims.at<float>(can.y, can.x + 50), 1);
  EXPECT_FLOAT_EQ(from_rims.at<float>(0, 0), 0);

  // Each prior of the can, measured past its walls, is the cylinder sqrt(r^2 - dy^2) along its
  // whole length (r to the first pixel outside, as the distances are measured); measured to the
  // whole outline its ends fall to the backdrop.
  const double r = can.height / 2.0 + 0.5, cy = can.y + (can.height - 1) / 2.0;
  const cv::Mat balls = ball_inflation(mask, from_rims), piece = inflation(mask, from_rims);
  const cv::Mat old = inflation(mask, inside);
  for (int y = can.y + 2; y < can.y + can.height - 2; ++y) {
    const double dy = std::abs(y - cy), truth = std::sqrt(r * r - dy * dy);
    for (const int x : {left, left + 3, can.x + 50, right}) {
      EXPECT_NEAR(balls.at<float>(y, x), truth, 1.0) << x << "," << y;
      EXPECT_NEAR(piece.at<float>(y, x), truth, 1.0) << x << "," << y;
    }
  }
  EXPECT_LT(old.at<float>(middle, left), 7);
}

TEST(StraightWalls, AnArcAMostlyBareOutlineAndTheFrameEdgeAreNoWalls) {
  const cv::Size size(160, 120);
  {
    // A disc seeded all round but a 60 deg arc (a sixth of its outline): the arc bows by 5 px.
    cv::Mat mask = cv::Mat::zeros(size, CV_8U);
    cv::circle(mask, {80, 60}, 40, cv::Scalar(255), cv::FILLED);
    cv::Mat ring;
    cv::dilate(mask, ring, cv::Mat());
    ring &= ~mask;
    cv::Mat seeds = ring.clone();
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const double angle = std::atan2(y - 60.0, x - 80.0) * 180 / CV_PI;
        if (std::abs(angle) < 30) seeds.at<unsigned char>(y, x) = 0;
      }
    ASSERT_GT(cv::countNonZero(ring) - cv::countNonZero(seeds), 20);
    const cv::Mat walls = straight_walls(mask, seeds);
    EXPECT_EQ(cv::countNonZero(walls), 0);
    const cv::Mat inside = distance_inside(mask);
    EXPECT_EQ(distance_past_walls(mask, walls, inside).data, inside.data);
  }
  {
    // A long plate whose rim test found a rim along one long side only (and at the far side's
    // two corners): its outline is mostly cliff, so that far side is no wall, straight and long
    // as it is (the march seeds the rim, the prior keeps the outline).
    const cv::Rect plate(20, 40, 120, 21);
    cv::Mat mask = cv::Mat::zeros(size, CV_8U);
    mask(plate).setTo(255);
    cv::Mat seeds = seeds_above_and_below(size, plate);
    seeds.row(plate.y + plate.height).setTo(0);
    const int bottom = plate.y + plate.height - 1;
    seeds.at<unsigned char>(bottom, plate.x - 1) = 255;
    seeds.at<unsigned char>(bottom, plate.x + plate.width) = 255;
    EXPECT_EQ(cv::countNonZero(straight_walls(mask, seeds)), 0);
  }
  {
    // A can running off the frame's left edge: that end is where the frame cuts it, no wall;
    // its right end is one.
    const cv::Rect can(0, 20, 100, 41);
    cv::Mat mask = cv::Mat::zeros(size, CV_8U);
    mask(can).setTo(255);
    const cv::Mat walls = straight_walls(mask, seeds_above_and_below(size, can));
    EXPECT_EQ(cv::countNonZero(walls.col(0)), 0);
    EXPECT_EQ(cv::countNonZero(walls.col(99)), can.height - 2);
  }
}

}  // namespace
}  // namespace shadescan
