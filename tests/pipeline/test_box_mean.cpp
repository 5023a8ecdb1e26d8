// box_mean_3x3 against cv::blur itself: the colour test's thresholds were measured on
// cv::blur's output, so it must be the same bytes.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "pipeline/backdrop/box_mean.hpp"

namespace shadescan {
namespace {

cv::Mat opencv_blur(const cv::Mat& bgr) {
  cv::Mat out;
  cv::blur(bgr, out, {3, 3});
  return out;
}

int differing_values(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::countNonZero(diff.reshape(1));
}

TEST(BoxMean, IsCvBlurOnRandomFramesOfEverySize) {
  cv::RNG rng(5);
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(2, 2), cv::Size(5, 3), cv::Size(1, 9),
                              cv::Size(16, 16), cv::Size(31, 17), cv::Size(640, 480)}) {
    cv::Mat bgr(size, CV_8UC3);
    rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
    const cv::Mat ours = box_mean_3x3(bgr);
    ASSERT_EQ(ours.size(), size);
    ASSERT_EQ(ours.type(), CV_8UC3);
    EXPECT_EQ(differing_values(ours, opencv_blur(bgr)), 0) << size;
  }
}

TEST(BoxMean, RoundsEverySumAsCvBlurDoes) {
  // A 3 x 3 frame whose centre's box sum is s, for every s an 8-bit box can have: the centre's
  // mean is then the division alone (the border pixels' own means differ, and are compared too).
  for (int s = 0; s <= 9 * 255; ++s) {
    cv::Mat bgr(3, 3, CV_8UC3, cv::Scalar::all(0));
    int left = s;
    for (int i = 0; i < 9 && left > 0; ++i) {
      const int v = std::min(left, 255);
      bgr.at<cv::Vec3b>(i / 3, i % 3) =
          cv::Vec3b(static_cast<unsigned char>(v), static_cast<unsigned char>(v / 2),
                    static_cast<unsigned char>(255 - v));
      left -= v;
    }
    ASSERT_EQ(differing_values(box_mean_3x3(bgr), opencv_blur(bgr)), 0) << "sum " << s;
  }
}

TEST(BoxMean, FlatFramesStayFlat) {
  const cv::Mat grey(48, 64, CV_8UC3, cv::Scalar(200, 180, 90));
  const cv::Mat mean = box_mean_3x3(grey);
  EXPECT_EQ(differing_values(mean, grey), 0);
}

}  // namespace
}  // namespace shadescan
