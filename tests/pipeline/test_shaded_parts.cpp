// The backdrop outline's shaded parts (pipeline/backdrop/shaded_parts.hpp): the side of a cream
// paint turned from the lamp is as dark as the cast shadow behind it, and too noisy pixel by
// pixel for the colour test to tell from the paper; averaged over the part the paper's edges cut
// out, its tint shows. The shadow itself, and a shaded part in the paper's own colour, are not
// taken.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pipeline/backdrop/backdrop_model.hpp"
#include "pipeline/backdrop/backdrop_outline.hpp"
#include "pipeline/backdrop/colour_test.hpp"
#include "pipeline/backdrop/shaded_parts.hpp"

namespace shadescan {
namespace {

const cv::Vec3d kPaper{0.78, 0.80, 0.82};  // BGR: a grey paper, a little warm
const cv::Vec3d kRed{0.15, 0.15, 0.75};
const cv::Vec3d kCream{0.74, 0.81, 0.87};  // 0.02 from the paper's chromaticity
constexpr double kShade = 0.28;            // the ambient share: the ear and the cast shadow alike

struct Picture {
  cv::Mat image;   // CV_8UC3
  cv::Mat body;    // the red disc, the mask the colour test finds
  cv::Mat ear;     // the shaded part beside it
  cv::Mat shadow;  // the paper in the cast shadow
};

// A red disc with an ear of `ear_paint` at its right, turned from the lamp (lit by the ambient
// share alone), and the cast shadow of both on the paper to the right with a penumbra of
// sigma 2 px; 4 x 4 samples a pixel, sensor noise sigma 1.5.
Picture picture(const cv::Vec3d& ear_paint) {
  const cv::Size size(320, 240);
  const cv::Point2d centre(120.3, 120.6);
  const double radius = 50;
  auto in_body = [&](double x, double y) {
    return std::hypot(x - centre.x, y - centre.y) < radius;
  };
  auto in_ear = [&](double x, double y) {
    return !in_body(x, y) && std::hypot((x - 180) / 28, (y - 120) / 14) < 1;
  };
  cv::Mat light(size, CV_32F, cv::Scalar(1));
  light(cv::Rect(150, 70, 150, 100)).setTo(kShade);
  cv::GaussianBlur(light, light, {0, 0}, 2);
  Picture out;
  out.image.create(size, CV_8UC3);
  out.body = cv::Mat::zeros(size, CV_8U);
  out.ear = cv::Mat::zeros(size, CV_8U);
  out.shadow = cv::Mat::zeros(size, CV_8U);
  cv::RNG rng(7);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      cv::Vec3d sum(0, 0, 0);
      int body = 0, ear = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / 4, py = y - 0.5 + (sy + 0.5) / 4;
          if (in_body(px, py)) {
            ++body;
            sum += kRed * 0.9;
          } else if (in_ear(px, py)) {
            ++ear;
            sum += ear_paint * kShade;
          } else {
            sum += kPaper * double(light.at<float>(y, x));
          }
        }
      for (int c = 0; c < 3; ++c)
        out.image.at<cv::Vec3b>(y, x)[c] =
            cv::saturate_cast<unsigned char>(255 * sum[c] / 16 + rng.gaussian(1.5));
      if (body >= 8) out.body.at<unsigned char>(y, x) = 255;
      if (ear >= 8) out.ear.at<unsigned char>(y, x) = 255;
      if (body + ear < 8 && light.at<float>(y, x) < 0.5f) out.shadow.at<unsigned char>(y, x) = 255;
    }
  }
  return out;
}

Params canny_params() { return Params{}; }

TEST(ShadedParts, TheShadedSideOfACreamPaintIsObjectItsShadowIsNot) {
  const Picture p = picture(kCream);
  const BackdropModel backdrop = backdrop_from_border(p.image);
  const cv::Mat pixels = object_pixels(p.image, backdrop);
  // Pixel by pixel the ear is the shadow's: the colour test calls most of it dim.
  const int ear = cv::countNonZero(p.ear);
  ASSERT_GT(ear, 900);  // ~1,000 px
  EXPECT_GT(cv::countNonZero(p.ear & (pixels == test_dim)), 0.8 * ear);
  const cv::Mat out = with_shaded_parts(p.body, pixels, p.image, backdrop, canny_params());
  EXPECT_EQ(cv::countNonZero(p.body & ~out), 0);
  EXPECT_GT(cv::countNonZero(p.ear & out), 0.85 * ear);
  // Of the shadow, the ear's half-covered edge at most (~60 px) and a pixel or two where the edge
  // has a gap: nothing 4 px away from it.
  EXPECT_LT(cv::countNonZero(p.shadow & out), 0.1 * ear);
  cv::Mat near_ear;
  cv::dilate(p.ear, near_ear, cv::getStructuringElement(cv::MORPH_RECT, {9, 9}));
  EXPECT_EQ(cv::countNonZero(p.shadow & out & ~near_ear), 0);
}

TEST(ShadedParts, AShadedPartOfThePapersOwnColourIsLeft) {
  // The same ear in the paper's colour: as dark as the shadow and of its colour, nothing tells
  // the two apart, and neither is taken.
  const Picture p = picture(kPaper);
  const BackdropModel backdrop = backdrop_from_border(p.image);
  const cv::Mat out = with_shaded_parts(p.body, object_pixels(p.image, backdrop), p.image, backdrop,
                                        canny_params());
  EXPECT_EQ(cv::countNonZero(out & ~p.body), 0);
}

TEST(ShadedParts, AFrameWithNoObjectIsLeftAlone) {
  const Picture p = picture(kCream);
  const BackdropModel backdrop = backdrop_from_border(p.image);
  const cv::Mat none = cv::Mat::zeros(p.image.size(), CV_8U);
  EXPECT_EQ(cv::countNonZero(with_shaded_parts(none, object_pixels(p.image, backdrop), p.image,
                                               backdrop, canny_params())),
            0);
}

}  // namespace
}  // namespace shadescan
