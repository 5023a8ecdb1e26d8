#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "pipeline/outline.hpp"

namespace shadescan {
namespace {

cv::Mat dark_frame() { return cv::Mat(240, 320, CV_8UC3, cv::Scalar(20, 20, 20)); }

double iou(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat i, u;
  cv::bitwise_and(a, b, i);
  cv::bitwise_or(a, b, u);
  return static_cast<double>(cv::countNonZero(i)) / cv::countNonZero(u);
}

TEST(Outline, LiesOnTheObjectEdgeWhateverTheDilation) {
  cv::Mat image = dark_frame();
  const cv::Rect object(60, 50, 150, 100);
  cv::rectangle(image, object, cv::Scalar(40, 160, 220), cv::FILLED);
  cv::Mat truth = cv::Mat::zeros(image.size(), CV_8U);
  cv::rectangle(truth, object, cv::Scalar(255), cv::FILLED);

  for (int iterations : {1, 3, 6}) {
    Params p;
    p.dilate_iterations = iterations;
    const Outline o = find_outline(image, p);
    ASSERT_EQ(o.components.size(), 1u) << iterations;
    // Without the compensating erosion the mask would grow by `iterations` px on every side.
    EXPECT_GT(iou(o.mask, truth), 0.97) << iterations;
    const cv::Rect box = cv::boundingRect(o.components[0].outer);
    EXPECT_NEAR(box.x, object.x, 1) << iterations;
    EXPECT_NEAR(box.width, object.width, 2) << iterations;
  }
}

TEST(Outline, DilationClosesAGapInTheEdge) {
  cv::Mat image = dark_frame();
  cv::circle(image, {160, 120}, 70, cv::Scalar(200, 200, 200), cv::FILLED);
  // Blend a short stretch of the rim into the backdrop: Canny sees no edge there.
  cv::line(image, {160 - 70, 120}, {160 - 65, 120}, cv::Scalar(30, 30, 30), 3);
  Params p;
  const Outline o = find_outline(image, p);
  ASSERT_EQ(o.components.size(), 1u);
  EXPECT_NEAR(o.components[0].area, CV_PI * 70 * 70, 0.05 * CV_PI * 70 * 70);
}

TEST(Outline, BlankImageHasNoObject) {
  const Outline o = find_outline(dark_frame(), Params{});
  EXPECT_TRUE(o.components.empty());
  EXPECT_EQ(cv::countNonZero(o.mask), 0);
}

TEST(Outline, KeepsTheLargestObjectsLargestFirst) {
  cv::Mat image = dark_frame();
  cv::rectangle(image, cv::Rect(20, 20, 60, 60), cv::Scalar(200, 200, 200), cv::FILLED);
  cv::rectangle(image, cv::Rect(150, 60, 120, 120), cv::Scalar(200, 200, 200), cv::FILLED);
  Params p;
  EXPECT_EQ(find_outline(image, p).components.size(), 1u);
  p.max_objects = 2;
  const Outline o = find_outline(image, p);
  ASSERT_EQ(o.components.size(), 2u);
  EXPECT_GT(o.components[0].area, o.components[1].area);
  EXPECT_NEAR(o.components[0].area, 119 * 119, 300);
}

TEST(Outline, MaskKeepsHoles) {
  cv::Mat mask = cv::Mat::zeros(240, 320, CV_8U);
  cv::circle(mask, {160, 120}, 100, cv::Scalar(255), cv::FILLED);
  cv::circle(mask, {160, 120}, 40, cv::Scalar(0), cv::FILLED);
  const Outline o = outline_from_mask(mask, Params{});
  ASSERT_EQ(o.components.size(), 1u);
  ASSERT_EQ(o.components[0].holes.size(), 1u);
  EXPECT_NEAR(o.components[0].area, CV_PI * (100 * 100 - 40 * 40), 0.03 * CV_PI * 100 * 100);
  EXPECT_EQ(o.mask.at<unsigned char>(120, 160), 0);
  EXPECT_EQ(o.mask.at<unsigned char>(120, 160 + 70), 255);
}

}  // namespace
}  // namespace shadescan
