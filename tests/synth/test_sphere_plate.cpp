// The paper's Fig. 2 as rendered: equal brightness on the plate and the cap's apex, a darker
// rim, and the true depths the scene documents.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "synth/scene.hpp"

namespace shadescan::synth {
namespace {

int value_at(const cv::Mat& hsv, cv::Point p) { return hsv.at<cv::Vec3b>(p)[2]; }

TEST(SpherePlate, PlateAndApexHaveEqualValueAndTheRimIsDarker) {
  const Scene s = sphere_plate();
  cv::Mat hsv;
  cv::cvtColor(s.image, hsv, cv::COLOR_BGR2HSV);
  // 640x480: u = 480, centre (319.5, 239.5); plate half side 180 px, cap base radius 120 px.
  const cv::Point apex(320, 240);
  const int plate_v = value_at(hsv, {160, 80});  // a plate corner region, outside the cap
  EXPECT_EQ(plate_v, 204);                       // 0.80 * 255, fully lit
  EXPECT_EQ(value_at(hsv, {480, 400}), plate_v);
  EXPECT_EQ(value_at(hsv, {150, 240}), plate_v);
  EXPECT_NEAR(value_at(hsv, apex), plate_v, 1);
  // Near the cap's foot (2 px inside its base circle) the surface is slanted: cos theta ~ 0.28.
  const int rim_v = value_at(hsv, {320 + 118, 240});
  EXPECT_LT(rim_v, plate_v / 2);
  EXPECT_GT(rim_v, 20);  // slanted, not vertical: the cap meets the plate at an angle
  // Brightness falls monotonically from the apex to the rim along a radius.
  int previous = value_at(hsv, apex);
  for (int dx = 10; dx <= 110; dx += 10) {
    const int v = value_at(hsv, {320 + dx, 240});
    EXPECT_LE(v, previous) << dx;
    previous = v;
  }
}

TEST(SpherePlate, DepthIsThePlateHeightPlusTheCap) {
  const Scene s = sphere_plate();
  // Plate 0.1 u = 48 px high; cap 0.2 u = 96 px high over a 120 px base radius (R = 123 px).
  EXPECT_FLOAT_EQ(s.depth.at<float>(80, 160), 48.0f);
  EXPECT_FLOAT_EQ(s.depth.at<float>(400, 480), 48.0f);
  EXPECT_NEAR(s.depth.at<float>(240, 320), 48.0 + 96.0, 0.01);
  const double radius = (120.0 * 120.0 + 96.0 * 96.0) / (2 * 96.0);
  const double rho = std::hypot(320 + 60 - 319.5, 240 - 239.5);
  EXPECT_NEAR(s.depth.at<float>(240, 380),
              48.0 + std::sqrt(radius * radius - rho * rho) - (radius - 96.0), 1e-3);
  EXPECT_EQ(s.depth.at<float>(10, 10), 0.0f);  // the backdrop
  // The plate is a square of side 360 px: columns 140..499, rows 60..419.
  EXPECT_EQ(s.mask.at<unsigned char>(240, 140), 255);
  EXPECT_EQ(s.mask.at<unsigned char>(240, 139), 0);
  EXPECT_EQ(s.mask.at<unsigned char>(419, 320), 255);
  EXPECT_EQ(s.mask.at<unsigned char>(420, 320), 0);
  EXPECT_EQ(cv::countNonZero(s.mask), 360 * 360);
}

}  // namespace
}  // namespace shadescan::synth
