#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/paper/outline.hpp"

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

TEST(Outline, InkDrawingOnWhiteIsFilled) {
  // A hand-drawn looking outline: thin dark strokes on paper, with small breaks, saved as JPEG.
  cv::Mat paper(240, 320, CV_8UC3, cv::Scalar(245, 248, 250));
  std::vector<cv::Point> star;
  for (int i = 0; i < 10; ++i) {
    const double a = CV_PI * i / 5, r = i % 2 ? 45 : 100;
    star.emplace_back(160 + static_cast<int>(r * std::sin(a)),
                      125 - static_cast<int>(r * std::cos(a)));
  }
  for (int i = 0; i < 10; ++i) {
    const cv::Point a = star[i], b = star[(i + 1) % 10];
    const cv::Point gap = a + (b - a) * 0.5, before = gap - (b - a) * 0.04;
    cv::line(paper, a, before, cv::Scalar(40, 40, 40), 2, cv::LINE_AA);  // a break of about 5 px
    cv::line(paper, gap + (b - a) * 0.04, b, cv::Scalar(40, 40, 40), 2, cv::LINE_AA);
  }
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", paper, jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
  const cv::Mat photo = cv::imdecode(jpeg, cv::IMREAD_COLOR);

  // Two 3x3 dilations (the default) bridge the breaks; one would not.
  const Outline o = find_outline(photo, Params{});
  ASSERT_EQ(o.components.size(), 1u);
  cv::Mat truth = cv::Mat::zeros(paper.size(), CV_8U);
  cv::fillPoly(truth, std::vector<std::vector<cv::Point>>{star}, cv::Scalar(255));
  EXPECT_GT(iou(o.mask, truth), 0.9);
  EXPECT_EQ(o.mask.at<unsigned char>(125, 160), 255) << "the inside of the drawing is object";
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
