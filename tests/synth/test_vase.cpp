// The vase's depth is the documented formula, worked out here independently at sample pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "synth/scene.hpp"

namespace shadescan::synth {
namespace {

double f(double y) {
  return 0.15 - 0.1 * y * std::pow(6 * y + 1, 2) * std::pow(y - 1, 2) * std::pow(3 * y - 2, 2);
}

TEST(Vase, DepthFollowsTheFormulaAtSamplePixels) {
  const Scene s = vase();
  // 640x480: u = 480, L = 432, S = 864, centre (319.5, 239.5), top = 23.5.
  const double L = 432, S = 864, cx = 319.5, top = 23.5;
  int inside = 0;
  for (const cv::Point p : {cv::Point(320, 240), cv::Point(300, 100), cv::Point(350, 400),
                            cv::Point(320, 30), cv::Point(250, 380), cv::Point(330, 150)}) {
    const double y = (p.y - top) / L, x = (p.x - cx) / S;
    const double w2 = f(y) * f(y) - x * x;
    SCOPED_TRACE(testing::Message() << p);
    if (w2 > 0) {
      ++inside;
      EXPECT_NEAR(s.depth.at<float>(p), S * std::sqrt(w2), 1e-3);
      EXPECT_EQ(s.mask.at<unsigned char>(p), 255);
    } else {
      EXPECT_EQ(s.depth.at<float>(p), 0.0f);
    }
  }
  EXPECT_GE(inside, 5);
  // The neck (f = 0.0097 at y = 0.282) is narrow; the belly (f = 0.148 near y = 0.7) is wide.
  const int neck_row = static_cast<int>(std::lround(top + 0.282 * L));
  const int belly_row = static_cast<int>(std::lround(top + 0.7 * L));
  const int neck = cv::countNonZero(s.mask.row(neck_row));
  const int belly = cv::countNonZero(s.mask.row(belly_row));
  EXPECT_NEAR(neck, 2 * S * f((neck_row - top) / L), 1.0);
  EXPECT_NEAR(belly, 2 * S * f((belly_row - top) / L), 1.0);
  // Rows beyond y in [0, 1] are backdrop.
  EXPECT_EQ(cv::countNonZero(s.mask.row(23)), 0);
  EXPECT_GT(cv::countNonZero(s.mask.row(24)), 0);
  EXPECT_GT(cv::countNonZero(s.mask.row(455)), 0);
  EXPECT_EQ(cv::countNonZero(s.mask.row(456)), 0);
}

TEST(Vase, EachRowIsAHalfCircleSoItsCentreIsFullyLit) {
  const Scene s = vase();
  // At x = 0 the cross-section is level across; only the profile's slope tilts the normal.
  // Where f'(y) = 0 (the belly's maximum) the normal is (0, 0, 1).
  double best = 0;
  for (int r = 300; r < 400; ++r) best = std::max(best, double(s.shading.at<float>(r, 320)));
  EXPECT_GT(best, 0.9999);
}

}  // namespace
}  // namespace shadescan::synth
