// The paper's Fig. 4 / Fig. 11 argument, as rendered: yellow letters and the red dome under one
// light level have equal HSV V but very different RGB grey.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "synth/scene.hpp"

namespace shadescan::synth {
namespace {

const cv::Vec3f red{0.10f, 0.10f, 0.86f};
const cv::Vec3f yellow{0.10f, 0.86f, 0.86f};

int grey_of(cv::Vec3d bgr) {
  return static_cast<int>(std::lround(0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2]));
}

TEST(LetteredDome, LettersAreYellowOnARedDomeInsideTheSilhouette) {
  const Scene s = lettered_dome();
  cv::Mat is_yellow, is_red;
  cv::inRange(s.albedo, yellow, yellow, is_yellow);
  cv::inRange(s.albedo, red, red, is_red);
  const int object = cv::countNonZero(s.mask);
  const int letters = cv::countNonZero(is_yellow);
  EXPECT_GT(letters, object / 25);  // the word is a visible part of the dome
  EXPECT_LT(letters, object / 3);
  EXPECT_EQ(letters + cv::countNonZero(is_red), object);  // every object pixel is one of the two
  EXPECT_EQ(cv::countNonZero(is_yellow & ~s.mask), 0);
  // The word sits in the middle: all of it within the central half of the dome's width.
  const cv::Rect box = cv::boundingRect(is_yellow);
  EXPECT_GT(box.x, 320 - 264);
  EXPECT_LT(box.x + box.width, 320 + 264);
  EXPECT_GT(box.width, 3 * box.height);
}

TEST(LetteredDome, LetterAndDomeAtTheSamePointHaveEqualValueButDifferentGrey) {
  const Scene s = lettered_dome();
  cv::Mat hsv, grey;
  cv::cvtColor(s.image, hsv, cv::COLOR_BGR2HSV);
  cv::cvtColor(s.image, grey, cv::COLOR_BGR2GRAY);
  int compared = 0;
  for (int r = 0; r < s.image.rows; r += 3) {
    for (int c = 0; c < s.image.cols; c += 3) {
      if (s.albedo.at<cv::Vec3f>(r, c) != yellow) continue;
      const double shading = s.shading.at<float>(r, c);
      if (shading < 0.5) continue;
      // What the red dome would show at this very point, rendered as the scene renders.
      cv::Vec3d red_here;
      for (int k = 0; k < 3; ++k) red_here[k] = std::round(255.0 * red[k] * shading);
      const int v = hsv.at<cv::Vec3b>(r, c)[2];
      EXPECT_NEAR(v, red_here[2], 1) << r << "," << c;
      // Grey differs by 0.587 * 0.76 * 255 * shading ~ 0.52 V: half the brightness range.
      EXPECT_GT(grey.at<unsigned char>(r, c) - grey_of(red_here), 0.45 * v) << r << "," << c;
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);

  // And on the picture alone: a letter pixel and a red pixel a few px away near the apex.
  bool found = false;
  for (int c = 300; c < 340 && !found; ++c) {
    for (int r = 200; r < 280 && !found; ++r) {
      if (s.albedo.at<cv::Vec3f>(r, c) != yellow) continue;
      for (int d = 1; d <= 4 && !found; ++d) {
        if (s.albedo.at<cv::Vec3f>(r, c + d) != red) continue;
        EXPECT_NEAR(hsv.at<cv::Vec3b>(r, c)[2], hsv.at<cv::Vec3b>(r, c + d)[2], 1);
        EXPECT_GT(grey.at<unsigned char>(r, c) - grey.at<unsigned char>(r, c + d), 100);
        found = true;
      }
    }
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace shadescan::synth
