// The lamp as the backdrop shows it (pipeline/sfs/cast_shadow.hpp): the cast shadow's side gives
// the lamp's azimuth and its darkness the ambient share; with them an outline that shows no rim
// gives the lamp's tilt (pipeline/sfs/light_estimate.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "pipeline/sfs/cast_shadow.hpp"
#include "pipeline/sfs/light_estimate.hpp"

namespace shadescan {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

double degrees_between(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) / kDeg;
}

cv::Vec3d lamp(double tilt_deg, double azimuth_deg) {
  const double t = tilt_deg * kDeg, p = azimuth_deg * kDeg;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

struct Frame {
  cv::Mat bgr, mask, field;
};

// A grey disc of radius 60 on a backdrop whose brightness falls off from left to right (the
// field), its shadow the disc moved `reach` px away from the lamp at `ratio` of the backdrop.
Frame disc_with_shadow(double azimuth_deg, double reach, double ratio) {
  Frame f;
  const cv::Size size(320, 240);
  f.field.create(size, CV_32F);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) f.field.at<float>(y, x) = 220.0f - 0.2f * x;
  f.mask = cv::Mat::zeros(size, CV_8U);
  const cv::Point centre(160, 120);
  cv::circle(f.mask, centre, 60, cv::Scalar(255), cv::FILLED);
  cv::Mat shadow = cv::Mat::zeros(size, CV_8U);
  const double p = azimuth_deg * kDeg;
  const cv::Point moved(static_cast<int>(std::lround(centre.x - reach * std::cos(p))),
                        static_cast<int>(std::lround(centre.y - reach * std::sin(p))));
  cv::circle(shadow, moved, 60, cv::Scalar(255), cv::FILLED);
  f.bgr.create(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const double lit = f.field.at<float>(y, x);
      const double v = f.mask.at<unsigned char>(y, x) != 0   ? 120
                       : shadow.at<unsigned char>(y, x) != 0 ? ratio * lit
                                                             : lit;
      const auto c = static_cast<unsigned char>(std::lround(v));
      f.bgr.at<cv::Vec3b>(y, x) = {c, c, c};
    }
  }
  return f;
}

TEST(CastShadow, ItsSideIsTheLampsAzimuthAndItsDarknessTheAmbient) {
  for (double azimuth : {40.0, 200.0, 300.0}) {
    const Frame f = disc_with_shadow(azimuth, 25, 0.26);
    const CastShadow s = read_cast_shadow(f.bgr, f.mask, f.field);
    ASSERT_GT(s.pixels, 1000) << azimuth;
    EXPECT_NEAR(std::remainder(s.azimuth / kDeg - azimuth, 360.0), 0.0, 2.0) << azimuth;
    EXPECT_NEAR(s.ratio, 0.26, 0.01) << azimuth;
    EXPECT_GT(s.concentration, 0.7) << azimuth;
  }
}

TEST(CastShadow, ItsDarknessIsReadInItsCore) {
  // A lamp near the axis throws a narrow shadow whose soft edge is most of it: read over every
  // pixel below the threshold it comes out too light.
  Frame f = disc_with_shadow(40, 12, 0.26);
  cv::Mat factor(f.bgr.size(), CV_32F);
  for (int y = 0; y < factor.rows; ++y)
    for (int x = 0; x < factor.cols; ++x)
      factor.at<float>(y, x) = f.bgr.at<cv::Vec3b>(y, x)[0] / f.field.at<float>(y, x);
  cv::GaussianBlur(factor, factor, {0, 0}, 1.5);
  for (int y = 0; y < factor.rows; ++y) {
    for (int x = 0; x < factor.cols; ++x) {
      if (f.mask.at<unsigned char>(y, x) != 0) continue;
      const double v = std::max(0.26f, factor.at<float>(y, x)) * f.field.at<float>(y, x);
      const auto c = static_cast<unsigned char>(std::lround(v));
      f.bgr.at<cv::Vec3b>(y, x) = {c, c, c};
    }
  }
  const CastShadow s = read_cast_shadow(f.bgr, f.mask, f.field);
  ASSERT_GT(s.pixels, 100);
  EXPECT_NEAR(s.ratio, 0.26, 0.025);
}

TEST(CastShadow, ADarkRingAllRoundShowsNoSide) {
  Frame f = disc_with_shadow(0, 0, 1);
  cv::Mat ring;
  cv::dilate(f.mask, ring, cv::getStructuringElement(cv::MORPH_ELLIPSE, {21, 21}));
  f.bgr.setTo(cv::Scalar(50, 50, 50), ring & ~f.mask);
  const CastShadow s = read_cast_shadow(f.bgr, f.mask, f.field);
  ASSERT_GT(s.pixels, 1000);
  EXPECT_LT(s.concentration, 0.05);
}

TEST(CastShadow, NoneIsReadWithoutAShadowOrALightField) {
  const Frame lit = disc_with_shadow(0, 0, 1);
  EXPECT_EQ(read_cast_shadow(lit.bgr, lit.mask, lit.field).pixels, 0);
  const Frame f = disc_with_shadow(40, 25, 0.26);
  EXPECT_EQ(read_cast_shadow(f.bgr, f.mask, cv::Mat()).pixels, 0);
  EXPECT_EQ(read_cast_shadow(f.bgr, cv::Mat::zeros(f.mask.size(), CV_8U), f.field).pixels, 0);
}

// The shading an outline meeting the backdrop at slant sigma reads under a lamp (tilt, azimuth)
// with ambient share a, everywhere inside a disc: S = a + (1 - a) n . L with the foot's normal
// n = (sin sigma n_out, cos sigma) at every pixel's direction from the centre. No rim anywhere.
struct Outline {
  cv::Mat shading, mask, inside;
};

Outline lit_outline(double sigma_deg, const cv::Vec3d& l, double a) {
  Outline o;
  const cv::Size size(241, 241);
  o.mask = cv::Mat::zeros(size, CV_8U);
  cv::circle(o.mask, {120, 120}, 100, cv::Scalar(255), cv::FILLED);
  cv::distanceTransform(o.mask, o.inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  o.shading = cv::Mat(size, CV_32F, cv::Scalar(1));
  const double s = std::sin(sigma_deg * kDeg), c = std::cos(sigma_deg * kDeg);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      if (o.mask.at<unsigned char>(y, x) == 0) continue;
      const double dx = x - 120, dy = y - 120, len = std::max(1.0, std::hypot(dx, dy));
      const double n_dot_l = s * (dx * l[0] + dy * l[1]) / len + c * l[2];
      o.shading.at<float>(y, x) = static_cast<float>(a + (1 - a) * std::max(0.0, n_dot_l));
    }
  }
  return o;
}

CastShadow shadow_under(const cv::Vec3d& l, double a) {
  CastShadow s;
  s.pixels = 500;
  s.azimuth = std::atan2(l[1], l[0]);
  s.concentration = 0.9;
  s.ratio = a / (a + (1 - a) * l[2]);
  return s;
}

TEST(ShadowLamp, AFaceFacingTheCameraGivesTheTiltWithTheShadow) {
  // A plate: its outline reads the face's S all round, a + (1 - a) cos t, which alone says
  // nothing of the lamp; beside the shadow's ratio it gives both the tilt and the ambient share.
  const cv::Vec3d truth = lamp(22, 130);
  const Outline plate = lit_outline(0, truth, 0.25);
  EXPECT_EQ(estimate_light(plate.shading, plate.mask, plate.inside).samples, 0);
  const LightEstimate e =
      estimate_light(plate.shading, plate.mask, plate.inside, {}, shadow_under(truth, 0.25));
  ASSERT_GT(e.samples, 0);
  EXPECT_LT(degrees_between(e.direction, truth), 1.0);
  EXPECT_NEAR(e.ambient, 0.25, 0.01);
}

TEST(ShadowLamp, TheFacesLevelIsReadClearOfItsEdge) {
  // The face's first pixels mix with what lies beside them (a lens's blur, the shadow's
  // penumbra): darker by 0.05 for 3 px, they would read the lamp 6 deg further off the axis.
  const cv::Vec3d truth = lamp(14, 60);
  Outline plate = lit_outline(0, truth, 0.25);
  plate.shading.setTo(plate.shading.at<float>(120, 120) - 0.05f,
                      (plate.inside <= 3.5f) & plate.mask);
  const LightEstimate e =
      estimate_light(plate.shading, plate.mask, plate.inside, {}, shadow_under(truth, 0.25));
  ASSERT_GT(e.samples, 0);
  EXPECT_LT(degrees_between(e.direction, truth), 1.0);
}

TEST(ShadowLamp, AFootAtASlantGivesTheTiltAndTheAmbientShare) {
  // The foot of a dome at 48 deg: its S swings with the lamp's azimuth. Alone the sinusoid has no
  // ambient share, and reads the tilt low; with the shadow's ratio it is read whole.
  const cv::Vec3d truth = lamp(18, 250);
  const Outline foot = lit_outline(48, truth, 0.25);
  const LightEstimate alone = estimate_light(foot.shading, foot.mask, foot.inside);
  ASSERT_GT(alone.samples, 0);
  EXPECT_EQ(alone.ambient, 0);
  const LightEstimate e =
      estimate_light(foot.shading, foot.mask, foot.inside, {}, shadow_under(truth, 0.25));
  ASSERT_GT(e.samples, 0);
  EXPECT_LT(degrees_between(e.direction, truth), 1.5);
  EXPECT_LT(degrees_between(e.direction, truth), degrees_between(alone.direction, truth));
  EXPECT_NEAR(e.ambient, 0.25, 0.02);
}

TEST(ShadowLamp, AShadowAllRoundChangesNothing) {
  const cv::Vec3d truth = lamp(18, 250);
  const Outline foot = lit_outline(48, truth, 0.25);
  CastShadow ring = shadow_under(truth, 0.25);
  ring.concentration = 0.1;
  const LightEstimate alone = estimate_light(foot.shading, foot.mask, foot.inside);
  const LightEstimate e = estimate_light(foot.shading, foot.mask, foot.inside, {}, ring);
  EXPECT_EQ(e.direction, alone.direction);
  EXPECT_EQ(e.ambient, alone.ambient);
}

}  // namespace
}  // namespace shadescan
