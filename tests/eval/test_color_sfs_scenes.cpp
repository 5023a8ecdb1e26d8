// The color-sfs stages on ground-truth scenes: paints, albedo, metric depth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "pipeline/pixel_values.hpp"
#include "pipeline/sfs/albedo.hpp"
#include "pipeline/sfs/color_sfs.hpp"
#include "pipeline/sfs/materials.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

// The scene's true albedo in V units (max channel), per distinct paint, sorted.
std::vector<double> true_albedos(const synth::Scene& s) {
  std::vector<double> out;
  for (int y = 0; y < s.mask.rows; ++y) {
    for (int x = 0; x < s.mask.cols; ++x) {
      if (s.mask.at<unsigned char>(y, x) == 0) continue;
      const auto& a = s.albedo.at<cv::Vec3f>(y, x);
      const double v = std::max({a[0], a[1], a[2]});
      if (std::none_of(out.begin(), out.end(), [&](double o) { return std::abs(o - v) < 1e-4; })) {
        out.push_back(v);
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Materials, FindsEveryPaintOfThePatchesScene) {
  const auto scene = synth::patches();
  const Materials m = segment_materials(scene.image, scene.mask, {});
  EXPECT_EQ(m.chroma.size(), 7u);  // the orange base and six patches
  EXPECT_EQ(std::accumulate(m.pixels.begin(), m.pixels.end(), 0), cv::countNonZero(scene.mask));
}

TEST(Materials, SettleWhereSomeKFitsTheTolerance) {
  // The clean patches: seven paints, within the tolerance. Through the kiosk camera the lettered
  // dome's colours fit no k (the lamp's tints, JPEG's colour): cut into the most paints allowed,
  // not settled. The vase's single terracotta still settles, in a few pieces.
  const Materials clean = segment_materials(synth::patches().image, synth::patches().mask, {});
  EXPECT_TRUE(clean.settled);
  EXPECT_EQ(clean.chroma.size(), 7u);
  for (const char* name : {"lettered-dome", "vase"}) {
    const synth::Scene kiosk =
        synth::kiosk_capture(synth::make_scene(name), synth::kiosk_for(name));
    const Materials m = segment_materials(kiosk.image, kiosk.mask, {});
    const bool vase = std::string(name) == "vase";
    EXPECT_EQ(m.settled, vase) << name;
    if (vase)
      EXPECT_LT(m.chroma.size(), 8u);
    else
      EXPECT_EQ(m.chroma.size(), 8u);
  }
}

TEST(Materials, ThePreviewOfEachKChangesNoPaint) {
  // Through the kiosk camera no k leaves 99.5 % of the samples within the tolerance, and every
  // k up to the most is tried; a quarter of the samples rules out the clear failures first. The
  // paints must be those of the search on every sample, clean and through the camera.
  MaterialOptions all;
  all.preview = false;
  std::size_t most = 0;
  for (const char* name : {"lettered-dome", "patches", "vase", "two-objects", "two-colour-dome"}) {
    const synth::Scene clean = synth::make_scene(name);
    for (const synth::Scene& scene : {clean, synth::kiosk_capture(clean, synth::kiosk_for(name)),
                                      synth::kiosk_capture(clean, synth::kiosk_for(name, 1))}) {
      const Materials fast = segment_materials(scene.image, scene.mask, {});
      const Materials full = segment_materials(scene.image, scene.mask, all);
      ASSERT_EQ(fast.chroma.size(), full.chroma.size()) << name;
      for (std::size_t c = 0; c < full.chroma.size(); ++c)
        EXPECT_EQ(fast.chroma[c], full.chroma[c]) << name << " paint " << c;
      EXPECT_EQ(cv::countNonZero(fast.label != full.label), 0) << name;
      most = std::max(most, full.chroma.size());
    }
  }
  EXPECT_EQ(most, 8u);  // some camera frame ran every k: the preview had k to rule out
}

TEST(Albedo, RecoversPaintsFromTheirBordersEvenOffTheTop) {
  // Most patches never face the camera; their albedo comes from the ratio across their border.
  const auto scene = synth::patches();
  const Materials m = segment_materials(scene.image, scene.mask, {});
  auto found = material_albedo(value_image(scene.image), scene.mask, m, 99);
  std::sort(found.begin(), found.end());
  const auto truth = true_albedos(scene);
  ASSERT_EQ(found.size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) EXPECT_NEAR(found[i], truth[i], 0.02) << i;
}

TEST(ColorSfs, TheVaseComesOutAsHalfCirclesInPx) {
  // With the light at the camera the solve is metric: depth in px like x and y.
  const auto scene = synth::vase();
  Params p;
  p.sfs_downsample = 1;
  const ShadingDepth sfs = color_sfs(scene.image, scene.mask, p);
  const int row = scene.mask.rows / 2;
  double peak = 0, truth = 0;
  for (int x = 0; x < scene.mask.cols; ++x) {
    peak = std::max(peak, static_cast<double>(sfs.depth.at<float>(row, x)));
    truth = std::max(truth, static_cast<double>(scene.depth.at<float>(row, x)));
  }
  EXPECT_NEAR(peak, truth, 0.1 * truth);
}

TEST(ColorSfs, ALowTwoColourDomeIsNotReadAsARimUnderAmbientLight) {
  // Its outline meets the backdrop at a slant: S is ~0.67 all round, which the rim's law fits as
  // well, as ambient light with the lamp at the camera. Taken for that (as it once was), the
  // ambient correction darkened the outline into a rim on part of it, the dome was seeded on one
  // side only and came out 3.5x too high and lopsided. Its S rises too slowly inwards for a rim of
  // the dome's size: no estimate, the outline seeded all round.
  const auto scene = synth::two_colour_dome();
  Params p;
  p.sfs_prior = "none";  // the shading's own depth, not the silhouette's
  const ShadingDepth sfs = color_sfs(scene.image, scene.mask, p);
  EXPECT_EQ(sfs.light.samples, 0);
  double peak = 0, truth = 0;
  cv::minMaxLoc(sfs.depth, nullptr, &peak);
  cv::minMaxLoc(scene.depth, nullptr, &truth);
  EXPECT_NEAR(peak, truth, 0.1 * truth);
  // Level: the two halves' depth at the same distance from the centre agrees.
  const int cy = sfs.depth.rows / 2, cx = sfs.depth.cols / 2, r = sfs.depth.cols / 6;
  const double left = sfs.depth.at<float>(cy, cx - r), right = sfs.depth.at<float>(cy, cx + r);
  EXPECT_NEAR(left, right, 0.05 * truth) << left << " against " << right;
}

}  // namespace
}  // namespace shadescan
