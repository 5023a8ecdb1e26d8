// Every scene's maps have the documented sizes, types and relations, at more than one size.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <opencv2/core.hpp>

#include "base/error.hpp"
#include "support/error_kind.hpp"
#include "synth/scene.hpp"

namespace shadescan::synth {
namespace {

class EveryScene : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScene, MapsHaveTheDocumentedTypesAndRelations) {
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(200, 150), cv::Size(96, 128)}) {
    const Scene s = make_scene(GetParam(), size);
    SCOPED_TRACE(GetParam() + " " + std::to_string(size.width) + "x" + std::to_string(size.height));
    EXPECT_EQ(s.name, GetParam());
    EXPECT_EQ(s.image.size(), size);
    EXPECT_EQ(s.image.type(), CV_8UC3);
    EXPECT_EQ(s.depth.size(), size);
    EXPECT_EQ(s.depth.type(), CV_32F);
    EXPECT_EQ(s.mask.size(), size);
    EXPECT_EQ(s.mask.type(), CV_8U);
    EXPECT_EQ(s.albedo.type(), CV_32FC3);
    EXPECT_EQ(s.shading.type(), CV_32F);

    // The mask is exactly depth > 0, and only 0 or 255.
    cv::Mat positive = s.depth > 0;
    EXPECT_EQ(cv::countNonZero(positive != s.mask), 0);
    EXPECT_EQ(cv::countNonZero((s.mask != 0) & (s.mask != 255)), 0);
    double min_depth = 0;
    cv::minMaxLoc(s.depth, &min_depth);
    EXPECT_GE(min_depth, 0.0);

    // The object is a sizeable part of the frame and does not touch the frame's border.
    const int object = cv::countNonZero(s.mask);
    EXPECT_GT(object, size.area() / 10);
    EXPECT_LT(object, size.area() * 9 / 10);
    cv::Mat border = s.mask.clone();
    border(cv::Rect(1, 1, size.width - 2, size.height - 2)).setTo(0);
    EXPECT_EQ(cv::countNonZero(border), 0);

    // The backdrop is pure white, the object never is.
    cv::Mat white;
    cv::inRange(s.image, cv::Scalar(255, 255, 255), cv::Scalar(255, 255, 255), white);
    EXPECT_EQ(cv::countNonZero(white & ~s.mask), size.area() - object);
    EXPECT_EQ(cv::countNonZero(white & s.mask), 0);

    // image = round(255 * albedo * shading) on every channel of every pixel.
    cv::Mat expected;
    cv::Mat shading3;
    cv::merge(std::vector<cv::Mat>{s.shading, s.shading, s.shading}, shading3);
    cv::Mat lit = s.albedo.mul(shading3) * 255.0;
    lit.convertTo(expected, CV_8UC3);
    cv::Mat diff;
    cv::absdiff(expected, s.image, diff);
    double worst = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    EXPECT_LE(worst, 1.0);

    // Shading is in (0, 1] on the object, 1 on the backdrop.
    double lo = 0, hi = 0;
    cv::minMaxLoc(s.shading, &lo, &hi, nullptr, nullptr, s.mask);
    EXPECT_GT(lo, 0.0);
    EXPECT_LE(hi, 1.0);
    cv::minMaxLoc(s.shading, &lo, nullptr, nullptr, nullptr, ~s.mask);
    EXPECT_EQ(lo, 1.0);
  }
}

// The analytic slopes behind the shading agree with central differences of the depth map:
// a wrong sign or scale in any scene's derivative would shade a different surface.
TEST_P(EveryScene, ShadingMatchesTheSlopeOfTheDepthMap) {
  const Scene s = make_scene(GetParam(), cv::Size(640, 480));
  int checked = 0, agreeing = 0;
  for (int r = 1; r + 1 < s.depth.rows; ++r) {
    for (int c = 1; c + 1 < s.depth.cols; ++c) {
      if (!s.mask.at<unsigned char>(r, c) || !s.mask.at<unsigned char>(r, c - 1) ||
          !s.mask.at<unsigned char>(r, c + 1) || !s.mask.at<unsigned char>(r - 1, c) ||
          !s.mask.at<unsigned char>(r + 1, c)) {
        continue;
      }
      const double p = (s.depth.at<float>(r, c + 1) - s.depth.at<float>(r, c - 1)) / 2;
      const double q = (s.depth.at<float>(r + 1, c) - s.depth.at<float>(r - 1, c)) / 2;
      const double from_depth = 1 / std::sqrt(1 + p * p + q * q);
      ++checked;
      if (std::abs(from_depth - s.shading.at<float>(r, c)) < 0.01) ++agreeing;
    }
  }
  ASSERT_GT(checked, 10000);
  // Only slope discontinuities (rims, the cap's foot) and steep rims may disagree.
  EXPECT_GT(static_cast<double>(agreeing) / checked, 0.97) << agreeing << " of " << checked;
}

TEST_P(EveryScene, IsDeterministicAndNoiseIsOptional) {
  const Scene a = make_scene(GetParam(), cv::Size(160, 120));
  const Scene b = make_scene(GetParam(), cv::Size(160, 120));
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);

  SceneOptions noisy;
  noisy.size = cv::Size(160, 120);
  noisy.noise_sigma = 3;
  const Scene n = make_scene(GetParam(), noisy);
  cv::Mat a_f, n_f;
  a.image.convertTo(a_f, CV_32FC3);
  n.image.convertTo(n_f, CV_32FC3);
  cv::Scalar mean, stddev;
  // On the object no channel comes near 255, and only the darkest rim pixels clip at 0.
  cv::meanStdDev(n_f - a_f, mean, stddev, a.mask);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(mean[c], 0.0, 0.3);
    EXPECT_NEAR(stddev[c], 3.0, 0.4);
  }
  EXPECT_EQ(cv::norm(a.depth, n.depth, cv::NORM_INF), 0.0);  // noise is in the picture only
  EXPECT_EQ(cv::norm(a.mask, n.mask, cv::NORM_INF), 0.0);
}

TEST_P(EveryScene, OffsetMovesTheObjectByWholePixels) {
  SceneOptions moved;
  moved.offset = {12, -7};
  const Scene a = make_scene(GetParam(), SceneOptions{});
  const Scene b = make_scene(GetParam(), moved);
  const cv::Rect src(0, 7, 640 - 12, 480 - 7), dst(12, 0, 640 - 12, 480 - 7);
  EXPECT_EQ(cv::norm(a.mask(src), b.mask(dst), cv::NORM_INF), 0.0);
  EXPECT_LT(cv::norm(a.depth(src), b.depth(dst), cv::NORM_INF), 1e-3);
  EXPECT_LE(cv::norm(a.image(src), b.image(dst), cv::NORM_INF), 1.0);
}

INSTANTIATE_TEST_SUITE_P(Synth, EveryScene, ::testing::ValuesIn(scene_names()),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

TEST(SceneRegistry, ListsTheScenesOfIssues2And5And9) {
  const std::vector<std::string> expected{"sphere-plate",   "lettered-dome", "vase",
                                          "patches",        "concave",       "two-objects",
                                          "two-colour-dome"};
  EXPECT_EQ(scene_names(), expected);
}

TEST(SceneRegistry, RefusesUnknownNamesAndBadOptionsAsUsageErrors) {
  EXPECT_EQ(test::thrown_kind([] { make_scene("teapot"); }), ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([] { make_scene("vase", cv::Size(0, 480)); }), ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([] { make_scene("vase", cv::Size(640, -1)); }), ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([] { make_scene("vase", cv::Size(max_side + 1, 480)); }),
            ErrorKind::usage);
  EXPECT_EQ(test::thrown_kind([] { lettered_dome(SceneOptions{{10, 10}}); }), ErrorKind::usage);
  SceneOptions nan_noise;
  nan_noise.noise_sigma = std::nan("");
  EXPECT_EQ(test::thrown_kind([&] { make_scene("vase", nan_noise); }), ErrorKind::usage);
  SceneOptions negative_noise;
  negative_noise.noise_sigma = -1;
  EXPECT_EQ(test::thrown_kind([&] { make_scene("concave", negative_noise); }), ErrorKind::usage);
  SceneOptions infinite_offset;
  infinite_offset.offset.x = INFINITY;
  EXPECT_EQ(test::thrown_kind([&] { make_scene("patches", infinite_offset); }), ErrorKind::usage);
}

}  // namespace
}  // namespace shadescan::synth
