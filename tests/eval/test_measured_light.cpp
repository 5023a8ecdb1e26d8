// color-sfs with the light measured from the frame (issue 9, part 3): the lamp read from the
// rim, the shading corrected for it and for the ambient share, the backdrop's fall-off divided
// out; and the silhouette-inflation baseline. Kiosk pictures come from synth/capture.hpp; the
// held-out variants (kiosk_for(name, 1)) are lamps nothing was tuned on.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <string>

#include "eval/metrics.hpp"
#include "eval/runner.hpp"
#include "eval/scanned.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/sfs/color_sfs.hpp"
#include "pipeline/sfs/inflation.hpp"
#include "pipeline/sfs/light_estimate.hpp"
#include "pipeline/sfs/prior_fusion.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

double degrees_between(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / std::numbers::pi;
}

// The shading alone (no fusion with the silhouette), so that the light's effect is what is seen.
Params color_sfs(const std::string& light) {
  Params p;
  p.mode = "color-sfs";
  p.sfs_light = light;
  p.sfs_prior = "none";
  return p;
}

double nrmse(const synth::Scene& scene, const Params& p) {
  const Reconstruction r = reconstruct(scene.image, p);
  return eval::agreement(r.depth, eval::true_depth_at(scene, r)).nrmse;
}

// A kiosk draw of a scene through the shipped color-sfs (its light measured, fused with the
// silhouette): how far its lamp is from the true one, and its NRMSE.
struct KioskRun {
  synth::KioskCapture kiosk;
  synth::Scene scene;
  Reconstruction r;
  double lamp_error_deg() const { return degrees_between(*r.light, synth::lamp_direction(kiosk)); }
  double nrmse() const { return eval::agreement(r.depth, eval::true_depth_at(scene, r)).nrmse; }
};

KioskRun shipped_color_sfs(const std::string& name, int variant) {
  KioskRun run;
  run.kiosk = synth::kiosk_for(name, variant);
  run.scene = synth::kiosk_capture(synth::make_scene(name), run.kiosk);
  Params p;
  p.mode = "color-sfs";
  run.r = reconstruct(run.scene.image, p);
  return run;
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

TEST(LightEstimate, ReadsTheLampFromAnOutlineThatIsNoRim) {
  // The two-colour dome meets the backdrop at 48 deg all round: no rim, so the rim's law shows no
  // lamp, but S round the outline swings with the lamp's azimuth (lit side, shaded side). Draws
  // 3 and 4 are the ones whose dome the camera's lamp twisted (NRMSE 0.19 and 0.16).
  for (int variant : {3, 4}) {
    const synth::KioskCapture k = synth::kiosk_for("two-colour-dome", variant);
    const synth::Scene scene = synth::kiosk_capture(synth::make_scene("two-colour-dome"), k);
    const Reconstruction r = reconstruct(scene.image, color_sfs("estimate"));
    ASSERT_TRUE(r.light) << variant;
    const cv::Vec3d truth = synth::lamp_direction(k);
    const double azimuth = std::atan2((*r.light)[1], (*r.light)[0]) * 180 / std::numbers::pi;
    const double true_azimuth = std::atan2(truth[1], truth[0]) * 180 / std::numbers::pi;
    EXPECT_NEAR(std::remainder(azimuth - true_azimuth, 360.0), 0.0, 5.0) << variant;
    EXPECT_LT(degrees_between(*r.light, truth), 8.0) << variant;
    EXPECT_GT(degrees_between(*r.light, {0, 0, 1}), 8.0) << variant << ": a lamp off the axis";
    Params fused = color_sfs("estimate");
    fused.sfs_prior = "inflation";
    EXPECT_LT(nrmse(scene, fused), 0.06) << variant;
  }
}

TEST(LightEstimate, APlatesLampIsReadFromItsCastShadow) {
  // Through the kiosk camera the sphere-on-plate's outline (its plate's edge) shows no lamp: it
  // swings by about 0.03, not the lamp's way, and on draw 1 it fits the rim's law with an
  // ambient share of 0.68, which the shadow beside it (0.20 of the lit paper) rules out. The
  // shadow gives the azimuth and the ambient share; the plate's face, beside them, the tilt.
  // Before: no lamp on draw 0, one 22 deg off on draw 1; NRMSE 0.135 and 0.095. Now 2.0 and 3.2
  // deg off (2.5 on draw 1 while the depth stages read the paper JPEG tinted beside the edge).
  for (int variant : {0, 1}) {
    const KioskRun run = shipped_color_sfs("sphere-plate", variant);
    ASSERT_TRUE(run.r.light) << variant;
    EXPECT_LT(run.lamp_error_deg(), 4.0) << variant;
    EXPECT_NEAR(run.r.ambient, run.kiosk.ambient, 0.08) << variant;
    EXPECT_LT(run.nrmse(), 0.06) << variant;
  }
}

TEST(LightEstimate, ARimFitSteeperThanAKiosksLampGivesWayToTheShadow) {
  // On draw 2 the plate's edge fits the rim's law with a lamp 45 deg off the axis (37 deg from
  // the true one, 17 deg off): beside a shadow, a fit beyond a kiosk's lamp is not taken.
  const KioskRun run = shipped_color_sfs("sphere-plate", 2);
  ASSERT_TRUE(run.r.light);
  EXPECT_LT(run.lamp_error_deg(), 3.0);
  EXPECT_LT(run.nrmse(), 0.125) << "0.146 under the rim fit's lamp";
}

TEST(LightEstimate, ARimTurnedFromTheLampStillShowsItsLamp) {
  // Concave's outline turned away from the lamp lies in the attached shadow, where S reads the
  // ambient share alone and does not rise for its first pixels: with those in, the rim's rise
  // read a surface far flatter than the object is wide, the rim fit was taken for no rim and
  // the lamp read round the outline instead (6.6 and 7.2 deg off on draws 2 and 8; NRMSE 0.058
  // and 0.062). Now 1.1 and 0.5 deg off, NRMSE 0.061 and 0.056 (0.049 and 0.051 while the depth
  // stages read the paper JPEG tinted beside the edge, which moved these two draws the other
  // way: the concave scene's mean over draws 40-119 moved by less than 0.001).
  for (int variant : {2, 8}) {
    const KioskRun run = shipped_color_sfs("concave", variant);
    ASSERT_TRUE(run.r.light) << variant;
    EXPECT_LT(run.lamp_error_deg(), 3.0) << variant;
    EXPECT_LT(run.nrmse(), 0.065) << variant;
  }
}

TEST(LightEstimate, ACliffBlurredAtItsFirstPixelIsNoRim) {
  // The vase's mouth and foot are cliffs whose first pixel the lens and JPEG darken: read as rims
  // they put the lamp 21.6 and 15.2 deg off on draws 7 and 11 (NRMSE 0.143 and 0.158).
  for (int variant : {7, 11}) {
    const KioskRun run = shipped_color_sfs("vase", variant);
    ASSERT_TRUE(run.r.light) << variant;
    EXPECT_LT(run.lamp_error_deg(), 5.0) << variant;  // measured: 2.6 and 3.0
    EXPECT_LT(run.nrmse(), 0.08) << variant;          // measured: 0.057 and 0.056
  }
}

TEST(LightEstimate, BlurredCliffsTakeTheOutlinesLampOnlyWhereItFits) {
  // The plate of draw 40 is mostly cliffs once its blurred ones count: the outline's lamp, read
  // from the shadow (left to the rims, 23.9 deg off, NRMSE 0.144). The vase of draw 10 is too,
  // but there the outline's lamp fits too roughly to take, and its rims' is kept (with the
  // camera's lamp instead, NRMSE 0.177).
  const KioskRun plate = shipped_color_sfs("sphere-plate", 40);
  ASSERT_TRUE(plate.r.light);
  EXPECT_LT(plate.lamp_error_deg(), 4.0);  // measured: 1.9
  EXPECT_LT(plate.nrmse(), 0.06);          // measured: 0.035
  const KioskRun vase = shipped_color_sfs("vase", 10);
  ASSERT_TRUE(vase.r.light);
  EXPECT_LT(vase.lamp_error_deg(), 5.0);  // measured: 2.9
  EXPECT_LT(vase.nrmse(), 0.1);           // measured: 0.066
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

TEST(PriorFusion, TheShadingsShareFollowsItsAgreementWithTheSilhouette) {
  EXPECT_DOUBLE_EQ(shading_share(0.95, false), 1.0);
  EXPECT_DOUBLE_EQ(shading_share(0.8, false), 1.0);
  EXPECT_DOUBLE_EQ(shading_share(0.55, false), 0.5);
  EXPECT_DOUBLE_EQ(shading_share(0.3, false), 0.0);
  EXPECT_DOUBLE_EQ(shading_share(-0.4, false), 0.0);
  EXPECT_DOUBLE_EQ(shading_share(0.95, true), 0.1) << "a corrected light is trusted less";
  EXPECT_DOUBLE_EQ(shading_share(0.95, true, true), 0.75) << "paints that settled, more";
  EXPECT_DOUBLE_EQ(shading_share(0.55, true, true), 0.375);
  EXPECT_DOUBLE_EQ(shading_share(0.95, false, true), 1.0);
}

TEST(PriorFusion, DisagreeingShadingGivesWayToTheSilhouettePerObject) {
  // Two discs; the "shading" depth is noise on the left one, a hemisphere twice the inflation's
  // height on the right one: overall they disagree, so each disc becomes its inflation, scaled
  // to its own depth.
  cv::Mat mask = cv::Mat::zeros(100, 220, CV_8U);
  cv::circle(mask, {50, 50}, 40, cv::Scalar(255), cv::FILLED);
  cv::circle(mask, {160, 50}, 40, cv::Scalar(255), cv::FILLED);
  cv::Mat inside;
  cv::distanceTransform(mask, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const cv::Mat prior = inflation(mask, inside);
  cv::Mat depth(mask.size(), CV_32F, cv::Scalar(0));
  cv::RNG rng(7);
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      if (mask.at<unsigned char>(y, x))
        depth.at<float>(y, x) =
            x < 110 ? static_cast<float>(rng.uniform(0.0, 80.0)) : 2 * prior.at<float>(y, x);
  const double share = fuse_with_inflation(depth, mask, prior, 1.0, false);
  EXPECT_LT(share, 1.0);
  // The right disc was the inflation's shape already: it stays (twice the height).
  EXPECT_NEAR(depth.at<float>(50, 160), 2 * prior.at<float>(50, 160), 0.02 * 80);
  // The left one becomes more of a dome: its centre above its edge.
  EXPECT_GT(depth.at<float>(50, 50), depth.at<float>(50, 14));
  EXPECT_EQ(depth.at<float>(0, 0), 0.0f);
}

// Issue 9: self-occluding shapes at least as good as the silhouette alone. On scanned animals
// under the kiosk lamp the shading alone is far worse than inflation (cow-0 0.202 against
// 0.145); fused, color-sfs is within 0.005 of it, and better than the shading alone by 0.007
// (bear-1, whose shading alone is 0.148) to 0.060 (cow-0).
TEST(PriorFusion, ScannedAnimalsThroughTheKioskAreAsGoodAsTheSilhouette) {
  eval::EvalOptions o;
  o.scenes = {"cow-0", "camel-1", "bear-1"};
  o.modes = {"color-sfs", "inflation"};
  o.captures = {"kiosk"};
  const auto fused = eval::run_eval(o);
  o.modes = {"color-sfs"};
  o.params.sfs_prior = "none";
  const auto alone = eval::run_eval(o);
  ASSERT_EQ(fused.size(), 6u);
  ASSERT_EQ(alone.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const double with = fused[2 * i].agreement.nrmse, silhouette = fused[2 * i + 1].agreement.nrmse;
    EXPECT_LT(with, silhouette + 0.005) << fused[2 * i].scene;
    EXPECT_LT(with, alone[i].agreement.nrmse - 0.005) << fused[2 * i].scene;
  }
}

// The scanned dragon through the kiosk, draw 18: the gap below its head shows the paper in its
// shadow (0.15 of the lit paper), beside the head's shadowed edge, which is darker than any
// shadow and so object by its level, not pale. Taken for a pale paint's patch it was filled
// (footprint IoU 0.985 -> 0.979, NRMSE 0.151 -> 0.173).
TEST(BackdropOutline, AHoleBesideAnObjectsDarkEdgeIsKept) {
  eval::EvalOptions o;
  o.scenes = {"ChineseDragon-10kv-1"};
  o.modes = {"color-sfs"};
  o.captures = {"kiosk"};
  o.kiosk_variant = 18;
  const auto rows = eval::run_eval(o);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_GT(rows[0].iou, 0.983);
  EXPECT_LT(rows[0].agreement.nrmse, 0.16);
}

// Issue 9: where the shading is informative the fused depth is better than the silhouette. The
// vase through the kiosk (draw 0): its rims beside the cast shadow and its cliffs told apart, its
// single paint settled, the fused depth is 0.091 against inflation's 0.178 (0.162 before both;
// 0.149 with the quarter share of unsettled paints).
TEST(PriorFusion, TheVaseThroughTheKioskIsFarBetterThanItsSilhouette) {
  eval::EvalOptions o;
  o.scenes = {"vase"};
  o.modes = {"color-sfs", "inflation"};
  o.captures = {"kiosk"};
  const auto rows = eval::run_eval(o);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_LT(rows[0].agreement.nrmse, 0.7 * rows[1].agreement.nrmse)
      << rows[0].agreement.nrmse << " against " << rows[1].agreement.nrmse;
}

// A clean render's scanned animal: its rough rim reads a lamp off the axis that is not there,
// with no ambient share, and its two to four paints settle. That light is no kiosk's: the
// shading keeps the share of a light not solved by, a tenth (three quarters cost the clean
// scanned shapes 0.1454 -> 0.1462).
TEST(PriorFusion, ARimsTiltWithoutAmbientLightEarnsNoTrust) {
  if (!eval::mesh_directory()) GTEST_SKIP() << "libcgal-demo's meshes are not installed";
  const synth::Scene scene = eval::make_scanned_scene(*eval::find_scanned("elephant-0"), {});
  Params p;
  p.mode = "color-sfs";
  const ShadingDepth sfs = color_sfs(scene.image, scene.mask, p);
  ASSERT_TRUE(sfs.materials.settled);
  ASSERT_GT(sfs.light.samples, 0);
  ASSERT_GT(degrees_between(sfs.light.direction, {0, 0, 1}), 5.0);
  ASSERT_LT(sfs.light.ambient, 0.1);
  EXPECT_LE(sfs.shading_share, 0.1);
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
