// color-sfs with the light measured from the frame (issue 9, part 3): the lamp read from the
// rim, the shading corrected for it and for the ambient share, the backdrop's fall-off divided
// out; and the silhouette-inflation baseline. Kiosk pictures come from synth/capture.hpp; the
// held-out variants (kiosk_for(name, 1)) are lamps nothing was tuned on.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "eval/metrics.hpp"
#include "eval/runner.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/sfs/color_sfs.hpp"
#include "pipeline/sfs/inflation.hpp"
#include "pipeline/sfs/light_estimate.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

double degrees_between(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / std::numbers::pi;
}

Params color_sfs(const std::string& light) {
  Params p;
  p.mode = "color-sfs";
  p.sfs_light = light;
  return p;
}

double nrmse(const synth::Scene& scene, const Params& p) {
  const Reconstruction r = reconstruct(scene.image, p);
  return eval::agreement(r.depth, eval::true_depth_at(scene, r)).nrmse;
}

TEST(LightEstimate, ReadsTheLampFromTheRimOfKioskPictures) {
  for (const char* name : {"lettered-dome", "two-objects", "concave"}) {
    for (int variant : {0, 1}) {
      const synth::KioskCapture k = synth::kiosk_for(name, variant);
      const synth::Scene scene = synth::kiosk_capture(synth::make_scene(name), k);
      const Reconstruction r = reconstruct(scene.image, color_sfs("estimate"));
      ASSERT_TRUE(r.light) << name << " " << variant;
      EXPECT_LT(degrees_between(*r.light, synth::lamp_direction(k)), 6.0)
          << name << " variant " << variant << ": lamp " << k.lamp_tilt_deg << " deg off, towards "
          << k.lamp_azimuth_deg << " deg";
      EXPECT_NEAR(cv::norm(*r.light), 1.0, 1e-9);
      EXPECT_GT(r.ambient, 0.1) << name << ": kiosk renders have a quarter of ambient light";
    }
  }
}

TEST(LightEstimate, FindsTheLampAtTheCameraOnCleanRenders) {
  for (const char* name : {"lettered-dome", "patches", "two-objects"}) {
    const Reconstruction r = reconstruct(synth::make_scene(name).image, color_sfs("estimate"));
    ASSERT_TRUE(r.light) << name;
    EXPECT_LT(degrees_between(*r.light, {0, 0, 1}), 2.0) << name;
    EXPECT_LT(r.ambient, 0.05) << name;
  }
}

TEST(LightEstimate, AnOutlineOfCliffsShowsNoLamp) {
  // The sphere-on-plate's outline is the plate's edge: lit like the plate up to it, no rim.
  const synth::Scene scene = synth::make_scene("sphere-plate");
  EXPECT_FALSE(reconstruct(scene.image, color_sfs("estimate")).light);
  cv::Mat inside;
  cv::distanceTransform(scene.mask, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat flat(scene.mask.size(), CV_32F, cv::Scalar(0.9));
  EXPECT_EQ(estimate_light(flat, scene.mask, inside).samples, 0);
}

TEST(LightEstimate, CameraLightMakesNoEstimate) {
  const synth::Scene scene = synth::make_scene("lettered-dome");
  EXPECT_FALSE(reconstruct(scene.image, color_sfs("camera")).light);
  Params value;
  value.mode = "value";
  EXPECT_FALSE(reconstruct(scene.image, value).light);
}

// The measured light is what makes color-sfs hold under a kiosk lamp: on a held-out lamp the
// dome's error falls to under half of what the paper's light at the camera gives (0.209 -> 0.058
// when measured), and on the clean render, where the lamp is at the camera, nothing changes.
TEST(MeasuredLight, HoldsTheDomeUnderAHeldOutKioskLamp) {
  const synth::Scene clean = synth::make_scene("lettered-dome");
  const synth::Scene kiosk = synth::kiosk_capture(clean, synth::kiosk_for("lettered-dome", 1));
  const double camera = nrmse(kiosk, color_sfs("camera"));
  const double measured = nrmse(kiosk, color_sfs("estimate"));
  EXPECT_LT(measured, 0.5 * camera) << "camera light " << camera << ", measured " << measured;
  EXPECT_LT(measured, 0.08);
  EXPECT_NEAR(nrmse(clean, color_sfs("estimate")), nrmse(clean, color_sfs("camera")), 0.002);
}

TEST(Inflation, ADiscComesOutAHemisphere) {
  cv::Mat mask = cv::Mat::zeros(201, 201, CV_8U);
  cv::circle(mask, {100, 100}, 80, cv::Scalar(255), cv::FILLED);
  cv::Mat inside;
  cv::distanceTransform(mask, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const cv::Mat z = inflation(mask, inside);
  const double r = 80.5;  // the distance transform's radius: to the first backdrop pixel
  EXPECT_NEAR(z.at<float>(100, 100), r, 1.0);
  for (const int dx : {20, 40, 60, 75}) {
    const double truth = std::sqrt(r * r - double(dx) * dx);
    EXPECT_NEAR(z.at<float>(100, 100 + dx), truth, 0.03 * r) << dx;
  }
  EXPECT_EQ(z.at<float>(0, 0), 0.0f);
}

TEST(Inflation, IsAModeOfItsOwnWithTheBackdropOutline) {
  const synth::Scene scene = synth::make_scene("lettered-dome");
  Params p;
  p.mode = "inflation";
  const Reconstruction r = reconstruct(scene.image, p);
  ASSERT_FALSE(r.depth.empty());
  EXPECT_TRUE(std::any_of(r.timings.begin(), r.timings.end(),
                          [](const StageTiming& t) { return t.stage == "inflation"; }));
  // The dome is a round body: inflation alone gets its shape, if not its height.
  EXPECT_GT(eval::agreement(r.depth, eval::true_depth_at(scene, r)).correlation, 0.95);
}

TEST(KioskVariant, IsAnotherDrawOfTheSameScene) {
  const synth::KioskCapture a = synth::kiosk_for("vase");
  const synth::KioskCapture b = synth::kiosk_for("vase", 0);
  const synth::KioskCapture c = synth::kiosk_for("vase", 1);
  EXPECT_EQ(a.lamp_azimuth_deg, b.lamp_azimuth_deg);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_NE(a.seed, c.seed);
  EXPECT_GT(std::abs(a.lamp_azimuth_deg - c.lamp_azimuth_deg), 1.0);
  EXPECT_GE(c.lamp_tilt_deg, 10.0);
  EXPECT_LE(c.lamp_tilt_deg, 25.0);
}

TEST(KioskVariant, EvalReportsTheLampError) {
  eval::EvalOptions o;
  o.scenes = {"two-objects"};
  o.modes = {"color-sfs", "value"};
  o.captures = {"kiosk"};
  o.kiosk_variant = 2;
  const auto rows = eval::run_eval(o);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_LT(rows[0].lamp_error_deg, 6.0);
  EXPECT_TRUE(std::isnan(rows[1].lamp_error_deg)) << "value makes no estimate";
}

}  // namespace
}  // namespace shadescan
