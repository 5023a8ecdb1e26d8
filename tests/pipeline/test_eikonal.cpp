// Fast marching against surfaces whose solution is known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "pipeline/sfs/eikonal.hpp"

namespace shadescan {
namespace {

cv::Mat outside_of(const cv::Mat& mask) { return mask == 0; }

TEST(FastMarching, UnitSpeedGivesTheDistanceToTheSilhouette) {
  cv::Mat mask = cv::Mat::zeros(201, 201, CV_8U);
  cv::circle(mask, {100, 100}, 80, cv::Scalar(255), cv::FILLED);
  const cv::Mat speed(mask.size(), CV_32F, cv::Scalar(1));
  const cv::Mat z = fast_marching(speed, mask, outside_of(mask));
  // First-order fast marching overestimates the Euclidean distance by a few percent at most.
  EXPECT_NEAR(z.at<float>(100, 100), 81.0, 81.0 * 0.04);
  EXPECT_NEAR(z.at<float>(100, 60), 41.0, 41.0 * 0.06);
  EXPECT_EQ(z.at<float>(0, 0), 0.0f);
}

TEST(FastMarching, RecoversAHemisphereFromItsSlope) {
  // z = sqrt(R^2 - r^2): |grad z| = r / z.
  const double R = 90;
  cv::Mat mask = cv::Mat::zeros(201, 201, CV_8U);
  cv::Mat speed(mask.size(), CV_32F, cv::Scalar(0));
  for (int y = 0; y < 201; ++y) {
    for (int x = 0; x < 201; ++x) {
      const double r2 = (x - 100.0) * (x - 100.0) + (y - 100.0) * (y - 100.0);
      if (r2 < R * R) {
        mask.at<unsigned char>(y, x) = 255;
        speed.at<float>(y, x) = static_cast<float>(std::sqrt(r2) / std::sqrt(R * R - r2));
      }
    }
  }
  const cv::Mat z = fast_marching(speed, mask, outside_of(mask));
  // The first step off the silhouette, where the slope is infinite, is short by up to half of
  // sqrt(2 R) px: a near-constant offset, which is why the shape is checked on differences.
  EXPECT_NEAR(z.at<float>(100, 100), R, R * 0.1);
  const double relief = z.at<float>(100, 100) - z.at<float>(100, 145);
  EXPECT_NEAR(relief, R - std::sqrt(R * R - 45 * 45), 0.5);
  const double flank = z.at<float>(100, 145) - z.at<float>(100, 180);
  EXPECT_NEAR(flank, std::sqrt(R * R - 45 * 45) - std::sqrt(R * R - 80 * 80), 2.0);
}

TEST(FastMarching, WallsDoNotSeedAndSeedsNeedNotSurround) {
  // A strip seeded on its left end only: z grows across the whole strip.
  cv::Mat mask = cv::Mat::zeros(20, 120, CV_8U);
  mask(cv::Rect(10, 5, 100, 10)).setTo(255);
  cv::Mat seeds = cv::Mat::zeros(mask.size(), CV_8U);
  seeds(cv::Rect(9, 5, 1, 10)).setTo(255);
  const cv::Mat speed(mask.size(), CV_32F, cv::Scalar(0.5));
  const cv::Mat z = fast_marching(speed, mask, seeds);
  EXPECT_NEAR(z.at<float>(10, 10), 0.5, 1e-4);
  EXPECT_NEAR(z.at<float>(10, 109), 50.0, 1e-3);
}

TEST(FastMarching, EqualValuesSettleInOneOrderWhateverTheFront) {
  // A square seeded all round at one speed: every ring of the front is a tie of equal values, and
  // the answer must still be the same on every run and symmetric under a transpose, as the tie
  // breaking (by index) does not favour an axis once the solution is settled.
  cv::Mat mask = cv::Mat::zeros(41, 41, CV_8U);
  mask(cv::Rect(1, 1, 39, 39)).setTo(255);
  const cv::Mat speed(mask.size(), CV_32F, cv::Scalar(1));
  const cv::Mat z = fast_marching(speed, mask, outside_of(mask));
  const cv::Mat again = fast_marching(speed, mask, outside_of(mask));
  EXPECT_EQ(cv::countNonZero(z != again), 0);
  EXPECT_EQ(cv::countNonZero(z != z.t()), 0);
  EXPECT_NEAR(z.at<float>(20, 20), 20.0, 20.0 * 0.1);
}

TEST(FastMarching, UnreachedPixelsAreZeroNotInfinite) {
  cv::Mat mask = cv::Mat::zeros(30, 30, CV_8U);
  mask(cv::Rect(5, 5, 20, 20)).setTo(255);
  const cv::Mat z = fast_marching(cv::Mat(mask.size(), CV_32F, cv::Scalar(3)), mask,
                                  cv::Mat::zeros(mask.size(), CV_8U));
  EXPECT_EQ(cv::countNonZero(z != 0), 0);
  double lo = 0, hi = 0;
  cv::minMaxLoc(z, &lo, &hi);
  EXPECT_TRUE(std::isfinite(lo) && std::isfinite(hi));
}

TEST(FastMarching, RefusesMismatchedInputs) {
  const cv::Mat mask = cv::Mat::zeros(10, 10, CV_8U);
  EXPECT_THROW(fast_marching(cv::Mat::zeros(10, 11, CV_32F), mask, mask), Error);
  EXPECT_THROW(fast_marching(cv::Mat::zeros(10, 10, CV_64F), mask, mask), Error);
}

// A hemisphere of radius R at the grid's centre lit from `light`: S = max(floor, n . L).
struct LitHemisphere {
  cv::Mat mask, speed, depth;
};

LitHemisphere lit_hemisphere(double R, const cv::Vec3d& light, double floor = 0.02) {
  const int n = static_cast<int>(2 * R) + 21, c = n / 2;
  LitHemisphere h{cv::Mat::zeros(n, n, CV_8U), cv::Mat::zeros(n, n, CV_32F),
                  cv::Mat::zeros(n, n, CV_32F)};
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double dx = x - c, dy = y - c, r2 = dx * dx + dy * dy;
      if (r2 >= R * R) continue;
      const double z = std::sqrt(R * R - r2);
      const double s = std::max(floor, (dx * light[0] + dy * light[1] + z * light[2]) / R);
      h.mask.at<unsigned char>(y, x) = 255;
      h.speed.at<float>(y, x) = static_cast<float>(std::sqrt(1 / (s * s) - 1));
      h.depth.at<float>(y, x) = static_cast<float>(z);
    }
  }
  return h;
}

double rms_inside(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  const cv::Mat d = a - b;
  return std::sqrt(cv::mean(d.mul(d), mask)[0]);
}

constexpr double kDeg = 3.14159265358979323846 / 180;

cv::Vec3d lamp(double tilt_deg, double azimuth_deg) {
  const double t = tilt_deg * kDeg, a = azimuth_deg * kDeg;
  return {std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), std::cos(t)};
}

TEST(FastMarchingOblique, WithTheLampAtTheCameraIsTheCameraMarch) {
  const LitHemisphere h = lit_hemisphere(60, {0, 0, 1});
  const cv::Mat seeds = outside_of(h.mask);
  const cv::Mat camera = fast_marching(h.speed, h.mask, seeds, 2.0);
  const cv::Mat oblique = fast_marching_oblique(h.speed, h.mask, seeds, {0, 0, 1}, 2.0, 50);
  double worst = 0;
  cv::minMaxLoc(cv::abs(camera - oblique), nullptr, &worst);
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(cv::countNonZero(oblique), 10000);
}

TEST(FastMarchingOblique, RecoversAHemisphereUnderATiltedLamp) {
  // Lit 20 deg off the axis, down and to the left: the camera's march reads the bright side as
  // flat and the dark side as steep, and leans the dome away from the lamp; the oblique one
  // keeps its top over the centre. Compared after removing each solve's offset (the first step
  // off the silhouette, as above), over the pixels the lamp reaches.
  const double R = 80;
  const cv::Vec3d light = lamp(20, 135);
  const LitHemisphere h = lit_hemisphere(R, light);
  const cv::Mat seeds = outside_of(h.mask);
  const cv::Mat camera = fast_marching(h.speed, h.mask, seeds);
  const cv::Mat oblique = fast_marching_oblique(h.speed, h.mask, seeds, light, 1.0, 50);
  cv::Mat lit = h.mask.clone();
  const int c = h.mask.cols / 2;
  cv::circle(lit, {c, c}, static_cast<int>(0.85 * R), cv::Scalar(0), 0);
  cv::Mat core = cv::Mat::zeros(h.mask.size(), CV_8U);
  cv::circle(core, {c, c}, static_cast<int>(0.8 * R), cv::Scalar(255), cv::FILLED);
  auto error = [&](const cv::Mat& z) {
    const double offset = cv::mean(h.depth - z, core)[0];
    return rms_inside(z + offset, h.depth, core);
  };
  EXPECT_LT(error(oblique), 0.03 * R);
  EXPECT_GT(error(camera), 2 * error(oblique));
  // The top: within 3 px of the centre for the oblique march.
  cv::Point top;
  cv::minMaxLoc(oblique, nullptr, nullptr, nullptr, &top, h.mask);
  EXPECT_LE(cv::norm(top - cv::Point(c, c)), 3.0);
}

TEST(FastMarchingOblique, AFlatPlateDoesNotSinkBelowTheBackdrop) {
  // A plate on the backdrop under a lamp 21 deg off the axis, seeded all round: its shading is
  // l_z, read 0.02 darker to 0.03 brighter (noise, an ambient share taken off a little too
  // large). Where it reads brighter the face seems turned to the lamp, and u, which only grows
  // from the seeds, cannot fall back to the plate's plane towards the lamp: before z >= 0 was
  // held, it sank by up to 5.3 px.
  const cv::Vec3d light = lamp(21, 0);
  cv::Mat mask = cv::Mat::zeros(120, 200, CV_8U);
  mask(cv::Rect(20, 20, 160, 80)).setTo(255);
  cv::Mat shading(mask.size(), CV_32F);
  cv::RNG rng(7);
  rng.fill(shading, cv::RNG::UNIFORM, light[2] - 0.02, std::min(1.0, light[2] + 0.03));
  cv::Mat speed(mask.size(), CV_32F);
  for (int y = 0; y < speed.rows; ++y) {
    for (int x = 0; x < speed.cols; ++x) {
      const double c = shading.at<float>(y, x);
      speed.at<float>(y, x) = static_cast<float>(std::sqrt(1 / (c * c) - 1));
    }
  }
  const cv::Mat z = fast_marching_oblique(speed, mask, outside_of(mask), light, 1.0, 50);
  double lowest = 0, highest = 0;
  cv::minMaxLoc(z, &lowest, &highest, nullptr, nullptr, mask);
  EXPECT_GE(lowest, -1e-3);  // u is a float near 150: its rounding
  // The noise still lifts it where it reads darker, by a few px at most over 160.
  EXPECT_LT(highest, 8.0);
}

TEST(FastMarchingOblique, RefusesALampBehindTheObject) {
  const LitHemisphere h = lit_hemisphere(10, {0, 0, 1});
  EXPECT_THROW(fast_marching_oblique(h.speed, h.mask, outside_of(h.mask), {1, 0, 0}, 1, 50), Error);
  EXPECT_THROW(fast_marching_oblique(h.speed, h.mask, outside_of(h.mask), {0, 0, 2}, 1, 50), Error);
}

}  // namespace
}  // namespace shadescan
