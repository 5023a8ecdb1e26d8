// The albedo of each paint from the ratio of V across the borders between paints, on hand-made
// pictures whose paints and shading are known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pipeline/sfs/albedo.hpp"
#include "pipeline/sfs/materials.hpp"

namespace shadescan {
namespace {

Materials two_paints(const cv::Mat& label) {
  Materials m;
  m.label = label;
  m.chroma = {{0.30f, 0.32f}, {0.31f, 0.33f}};
  m.pixels = {cv::countNonZero(label == 0), cv::countNonZero(label == 1)};
  return m;
}

struct Pixel {
  int paint;
  float value;
};

// albedo[1] / albedo[0] of a picture painted pixel by pixel, every pixel object: paint(x, y)
// gives each pixel's label (0 or 1) and V.
template <class Paint>
double albedo_ratio(int width, int height, Paint paint, int pixel_mean = 1) {
  const cv::Mat mask(height, width, CV_8U, cv::Scalar(255));
  cv::Mat value(height, width, CV_32F), label(height, width, CV_8U);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Pixel p = paint(x, y);
      label.at<unsigned char>(y, x) = static_cast<unsigned char>(p.paint);
      value.at<float>(y, x) = p.value;
    }
  }
  const std::vector<double> albedo =
      material_albedo(value, mask, two_paints(label), 99, {}, pixel_mean);
  EXPECT_EQ(albedo.size(), 2u);
  return albedo.size() == 2 ? albedo[1] / albedo[0] : 0;
}

TEST(Albedo, ASphereOnAPlateOfItsOwnPaintIsNotReadAcrossItsRim) {
  // One paint the camera's tints split into two "paints": the plate (0) with a patch of it
  // labelled 1, and a sphere (1) standing on it, lit from the camera. The patch's border is a
  // border on a flat surface (ratio 1); the sphere's border is its occluding rim, where its V
  // falls to 0 and the plate's stays: a ratio of 0.1-0.3 that is no albedo ratio. The rim has
  // three times the patch's pairs, so their median read the sphere's paint as a third of the
  // plate's.
  constexpr double kRadius = 60;
  constexpr float kPaint = 0.8f;
  const double ratio = albedo_ratio(300, 300, [&](int x, int y) {
    const double r2 = (x - 150.0) * (x - 150.0) + (y - 150.0) * (y - 150.0);
    if (r2 < kRadius * kRadius)
      return Pixel{1, kPaint * static_cast<float>(std::sqrt(1 - r2 / (kRadius * kRadius)))};
    const bool patch = x >= 30 && x < 90 && y >= 30 && y < 50;
    return Pixel{patch ? 1 : 0, kPaint};
  });
  EXPECT_NEAR(ratio, 1.0, 0.01);
}

TEST(Albedo, ABorderWhoseLabelsAlternateStillJoinsItsPaints) {
  // Two paints (0.8 and 0.6) on a surface whose shading falls from 1 to 0.2 across the picture;
  // the paint on the right never faces the lamp, so only the border tells its albedo. Along the
  // border the labels alternate pixel by pixel for 8 columns, as a camera's blurred colours do:
  // no pair across it has its own paint one pixel further on, so none is steady, and the border
  // is read from all its pairs rather than left out (which would put the right paint's top at
  // S = 1: an albedo of 0.36).
  constexpr int kBorder = 100;
  const double ratio = albedo_ratio(200, 100, [&](int x, int y) {
    int paint = x < kBorder ? 0 : 1;
    if (x >= kBorder - 4 && x < kBorder + 4) paint = (x + y) % 2;
    const float shading = 1.0f - 0.004f * static_cast<float>(x);
    return Pixel{paint, (paint == 0 ? 0.8f : 0.6f) * shading};
  });
  EXPECT_NEAR(ratio, 0.75, 0.02);
}

TEST(Albedo, OnAGridOfMeansAShadowsEdgeIsNoSteadyBorder) {
  // One paint on a plate, the right half in a shadow (V 0.8 -> 0.4 over a penumbra falling 5 % a
  // pixel), labelled apart from the lit half by the ambient light's tint; a patch of the
  // shadow's label on the lit side, on the flat plate. Within the penumbra V goes on within a
  // tenth a pixel, as a steady border's does through a single pixel's noise; on a grid of 3 x 3
  // means, whose noise is a third, it is not steady, and the patch's border gives the ratio: 1.
  constexpr int kPenumbra = 150;
  const double ratio = albedo_ratio(
      300, 200,
      [&](int x, int y) {
        const int into = std::clamp(x - (kPenumbra - 1), 0, 10);
        const bool patch = x >= 20 && x < 60 && y >= 20 && y < 40;
        return Pixel{x < kPenumbra + 5 && !patch ? 1 : 0,
                     0.8f * (1.0f - 0.05f * static_cast<float>(into))};
      },
      3);
  EXPECT_NEAR(ratio, 1.0, 0.01);
}

TEST(Albedo, ObjectsLyingApartAreSolvedApart) {
  // Two domes lit from the camera, a dark paint (0.5) on the left and a bright one (0.9) on the
  // right, each ringed by the same third "paint" with the shading of the dome it is on, as the
  // mixed pixels of a camera's outlines are. Across the rings the two paints chain into one
  // group with one top, the bright dome's, and the dark dome read S of at most 0.56; solved
  // apart, each dome's top faces the light.
  constexpr int kRadius = 35;
  cv::Mat mask(100, 200, CV_8U, cv::Scalar(0)), value(100, 200, CV_32F, cv::Scalar(0));
  cv::Mat label(100, 200, CV_8U, cv::Scalar(0));
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 200; ++x) {
      const bool left = x < 100;
      const double dx = x - (left ? 50.0 : 150.0), dy = y - 50.0, r2 = dx * dx + dy * dy;
      if (r2 >= kRadius * kRadius) continue;
      mask.at<unsigned char>(y, x) = 255;
      const double up = std::sqrt(1 - r2 / (kRadius * kRadius));
      value.at<float>(y, x) = static_cast<float>((left ? 0.5 : 0.9) * up);
      label.at<unsigned char>(y, x) = r2 > 30 * 30 ? 2 : left ? 0 : 1;
    }
  }
  Materials m = two_paints(label);
  m.chroma.push_back({0.32f, 0.33f});
  m.pixels.push_back(cv::countNonZero((label == 2) & mask));
  // Joined, the dark paint takes the bright dome's top.
  EXPECT_GT(material_albedo(value, mask, m, 99)[0], 0.8);
  const Materials apart = split_by_object(m, mask);
  ASSERT_EQ(apart.chroma.size(), 6u);
  const std::vector<double> albedo = material_albedo(value, mask, apart, 99);
  EXPECT_NEAR(albedo[apart.label.at<unsigned char>(50, 50)], 0.5, 0.02);
  EXPECT_NEAR(albedo[apart.label.at<unsigned char>(50, 150)], 0.9, 0.03);
}

}  // namespace
}  // namespace shadescan
