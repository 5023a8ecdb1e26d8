// The color-sfs stages on hand-made inputs: shading on awkward colours, rim seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pipeline/reconstruct.hpp"
#include "pipeline/sfs/color_sfs.hpp"
#include "pipeline/sfs/soft_silhouette.hpp"

namespace shadescan {
namespace {

TEST(Shading, IsFiniteAndClampedOnBlackGreyAndWhitePixels) {
  // Black, mid grey, white and a saturated red on one object: no NaN, S within [min, 1].
  cv::Mat bgr(40, 160, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8U);
  mask(cv::Rect(0, 10, 160, 20)).setTo(255);
  bgr(cv::Rect(0, 10, 40, 20)).setTo(cv::Scalar(0, 0, 0));
  bgr(cv::Rect(40, 10, 40, 20)).setTo(cv::Scalar(128, 128, 128));
  bgr(cv::Rect(80, 10, 40, 20)).setTo(cv::Scalar(255, 255, 255));
  bgr(cv::Rect(120, 10, 40, 20)).setTo(cv::Scalar(0, 0, 200));
  Params p;
  p.sfs_downsample = 1;  // maps at the image's own size
  const ShadingDepth sfs = color_sfs(bgr, mask, p);
  double lo = 0, hi = 0;
  cv::minMaxLoc(sfs.shading, &lo, &hi, nullptr, nullptr, mask);
  EXPECT_GE(lo, p.sfs_min_shading - 1e-6);
  EXPECT_LE(hi, 1.0);
  cv::minMaxLoc(sfs.depth, &lo, &hi);
  EXPECT_TRUE(std::isfinite(lo) && std::isfinite(hi));
  EXPECT_GE(lo, 0.0);
  for (double a : sfs.albedo) EXPECT_GT(a, 0.0);
}

// A hemisphere of radius r, grey paint, with a band of near-black paint across its middle.
cv::Mat banded_hemisphere(int size, double r, bool band, cv::Mat& mask) {
  cv::Mat bgr(size, size, CV_8UC3, cv::Scalar::all(255));
  mask = cv::Mat::zeros(size, size, CV_8U);
  const double c = (size - 1) / 2.0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const double r2 = (x - c) * (x - c) + (y - c) * (y - c);
      if (r2 >= r * r) continue;
      const double s = std::sqrt(r * r - r2) / r;  // n.l with the light at the camera
      const double albedo = band && std::abs(y - c) < 10 ? 0.02 : 0.8;
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b::all(cv::saturate_cast<unsigned char>(255 * albedo * s));
      mask.at<unsigned char>(y, x) = 255;
    }
  }
  return bgr;
}

TEST(ColorSfs, ABlackBandTakesTheShapeAroundIt) {
  cv::Mat mask;
  Params p;
  p.sfs_downsample = 1;
  const ShadingDepth plain = color_sfs(banded_hemisphere(241, 100, false, mask), mask, p);
  const ShadingDepth banded = color_sfs(banded_hemisphere(241, 100, true, mask), mask, p);
  // Read as shading, the band would be walls of slope 50 (a ridge hundreds of px high); filled
  // in from the grey paint around it, the dome stays within 7 % of the dome without the band
  // (measured: 4 to 5.5 px of 70 to 90 px, at most 6.1 %).
  for (const cv::Point at : {cv::Point(120, 120), cv::Point(60, 120), cv::Point(120, 100)}) {
    EXPECT_NEAR(banded.depth.at<float>(at), plain.depth.at<float>(at),
                0.07 * plain.depth.at<float>(at))
        << at;
  }
  EXPECT_GT(plain.depth.at<float>(120, 120), 80.0f);  // the first step off the rim is short
}

// On a frame whose outline was found reduced 3 times, the solve's grid pixel is the mean of the
// 3 x 3 pixels about it on its own side of the outline: the noise a third, the rim as dark.
TEST(ColorSfs, AWorkFramesGridPixelIsAMeanOnItsSideOfTheOutline) {
  cv::Mat mask;
  const cv::Mat clean = banded_hemisphere(361, 150, false, mask);
  cv::Mat noise(clean.size(), CV_16SC3), noisy;
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, 0, 6);
  clean.convertTo(noisy, CV_16SC3);
  noisy += noise;
  noisy.convertTo(noisy, CV_8UC3);
  Params p;
  p.sfs_downsample = 6;
  const cv::Mat truth = color_sfs(clean, mask, p).shading;
  cv::Mat grid_mask(truth.size(), CV_8U);  // the grid's object pixels: each cell's middle one
  for (int y = 0; y < grid_mask.rows; ++y)
    for (int x = 0; x < grid_mask.cols; ++x)
      grid_mask.at<unsigned char>(y, x) = mask.at<unsigned char>(
          std::min(y * 6 + 3, mask.rows - 1), std::min(x * 6 + 3, mask.cols - 1));
  cv::Mat inner, rim;
  cv::erode(grid_mask, inner, cv::Mat());
  rim = grid_mask & ~inner;
  const auto spread = [&](const cv::Mat& s) {  // RMS of the shading's error inside
    cv::Mat d = s - truth;
    return std::sqrt(cv::mean(d.mul(d), inner)[0]);
  };
  const cv::Mat one = color_sfs(noisy, mask, p).shading;
  const cv::Mat three = color_sfs(noisy, mask, p, {}, 3, mask).shading;
  const cv::Mat plain = color_sfs(noisy, mask, p, {}, 3, cv::Mat(mask.size(), CV_8U, 255)).shading;
  // Measured: 0.026 from the middle pixel alone, 0.008 from the means.
  EXPECT_LT(spread(three), 0.5 * spread(one)) << spread(three) << " " << spread(one);
  // The rim as dark as without noise (measured: 0.389; the means 0.397); a mean over the backdrop
  // as well lights it (0.452).
  const double rim_truth = cv::mean(truth, rim)[0], rim_three = cv::mean(three, rim)[0];
  EXPECT_NEAR(rim_three, rim_truth, 0.02);
  EXPECT_GT(cv::mean(plain, rim)[0], rim_three + 0.03);
}

TEST(ColorSfs, AnObjectBlackAllOverComesOutFlat) {
  cv::Mat bgr(120, 160, CV_8UC3, cv::Scalar::all(255));
  cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8U);
  cv::circle(bgr, {80, 60}, 40, cv::Scalar::all(0), cv::FILLED);
  cv::circle(mask, {80, 60}, 40, cv::Scalar(255), cv::FILLED);
  Params p;
  p.sfs_downsample = 1;
  const ShadingDepth sfs = color_sfs(bgr, mask, p);
  double hi = 0;
  cv::minMaxLoc(sfs.depth, nullptr, &hi);
  EXPECT_LT(hi, 20.0);  // not a cone of slope 50 (2000 px high)
}

// A can lying on a white backdrop, lit from the camera and by ambient light: its long sides are
// rims, its flat ends are seen edge-on, walls the surface stands at its full height beside. The
// ambient share the rims show is a light other than the paper's, so the silhouette prior gets a
// quarter of the depth.
TEST(ColorSfs, ACanLyingDownStandsAtItsFullHeightAtItsEnds) {
  const double r = 30;
  cv::Mat bgr(100, 220, CV_8UC3, cv::Scalar::all(255));
  cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8U);
  const double cy = 49.5;
  for (int y = 0; y < bgr.rows; ++y) {
    const double dy = std::abs(y - cy);
    if (dy >= r) continue;
    const double s = 0.3 + 0.7 * std::sqrt(r * r - dy * dy) / r;  // ambient + n . l
    for (int x = 30; x < 190; ++x) {
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(40, 90, 200) * s;
      mask.at<unsigned char>(y, x) = 255;
    }
  }
  Params p;
  p.sfs_downsample = 1;
  const ShadingDepth sfs = color_sfs(bgr, mask, p);
  const float middle = sfs.depth.at<float>(50, 110);
  EXPECT_GT(middle, 20.0f);
  EXPECT_LT(sfs.shading_share, 1.0);
  // 0.97-1.0 of it; fused with a prior that took the ends for outline, 0.81-0.84.
  for (const int x : {30, 31, 188, 189}) EXPECT_GT(sfs.depth.at<float>(50, x), 0.92 * middle) << x;
}

TEST(RimSeeds, SeedOnlyWhereTheSilhouetteIsARim) {
  // A bar whose left half is a cylinder lying along it (S rising from the long sides inwards, a
  // rim) and whose right half is uniformly dark (a cliff: dark, but not rising inwards).
  cv::Mat mask = cv::Mat::zeros(40, 80, CV_8U);
  mask(cv::Rect(10, 10, 60, 20)).setTo(255);
  cv::Mat shading(mask.size(), CV_32F, cv::Scalar(1));
  for (int y = 10; y < 30; ++y) {
    const double d = std::min(y - 10, 29 - y) + 0.5;  // px from the long sides
    shading(cv::Rect(10, y, 30, 1)).setTo(std::min(1.0, std::sqrt(2 * d / 10.0)));
  }
  shading(cv::Rect(40, 10, 30, 20)).setTo(0.2);
  const cv::Mat seeds = rim_seeds(shading, mask, 0.5);
  EXPECT_EQ(seeds.at<unsigned char>(9, 25), 255);   // above the cylinder
  EXPECT_EQ(seeds.at<unsigned char>(30, 25), 255);  // below it
  EXPECT_EQ(seeds.at<unsigned char>(9, 55), 0);     // above the dark flat half
  EXPECT_EQ(seeds.at<unsigned char>(20, 70), 0);    // at its end
  EXPECT_EQ(cv::countNonZero(seeds & mask), 0);
  // color_sfs hands in the distance it computed for the fill: the seeds must not change.
  const cv::Mat given = rim_seeds(shading, mask, 0.5, distance_inside(mask));
  EXPECT_EQ(cv::countNonZero(given != seeds), 0);
}

TEST(RimSeeds, UnderAnObliqueLampBothSidesOfTheRimAreSeeded) {
  // A hemisphere lit 25 deg off the axis from the right: S = n . L. Towards the lamp the rim
  // reads sin 25 = 0.42 and brightens inwards by less than 1.5 times; away from it the first
  // pixels lie in the attached shadow, dark and not rising. Read as under the camera's lamp
  // most of the outline fails the test; with the lamp, the whole outline is a rim.
  const int n = 161, c = 80;
  const double R = 70, t = 25 * 3.14159265358979323846 / 180;
  const cv::Vec3d light(std::sin(t), 0, std::cos(t));
  cv::Mat mask = cv::Mat::zeros(n, n, CV_8U);
  cv::Mat shading(mask.size(), CV_32F, cv::Scalar(1));
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double dx = x - c, dy = y - c, r2 = dx * dx + dy * dy;
      if (r2 >= R * R) continue;
      mask.at<unsigned char>(y, x) = 255;
      const double s = (dx * light[0] + dy * light[1] + std::sqrt(R * R - r2) * light[2]) / R;
      shading.at<float>(y, x) = static_cast<float>(std::max(0.02, s));
    }
  }
  const cv::Mat outline = (mask == 0) & [&] {
    cv::Mat grown;
    cv::dilate(mask, grown, cv::getStructuringElement(cv::MORPH_CROSS, {3, 3}));
    return grown;
  }();
  const int total = cv::countNonZero(outline);
  const cv::Mat camera = rim_seeds(shading, mask, 0.5);
  const cv::Mat oblique =
      rim_seeds(shading, mask, 0.5, distance_inside(mask), light, soft_silhouette(mask));
  EXPECT_LT(cv::countNonZero(camera & outline), total / 2);
  EXPECT_GT(cv::countNonZero(oblique & outline), total * 95 / 100);
  // The lamp's side (x > c + 0.9 R) and the shadow's (x < c - 0.9 R), one at a time.
  EXPECT_EQ(oblique.at<unsigned char>(c, c + 70), 255);
  EXPECT_EQ(oblique.at<unsigned char>(c, c - 70), 255);
  EXPECT_EQ(camera.at<unsigned char>(c, c + 70), 0);

  // Every other border pixel half on the paper (brighter by 0.3, as a pixel of the edge mixing in
  // the backdrop reads): the lamp's side is still a rim, read at the darker pixels beside.
  cv::Mat inner;
  cv::erode(mask, inner, cv::Mat());
  cv::Mat mixed = shading.clone();
  for (int y = 0; y < n; ++y) {
    for (int x = (y % 2); x < n; x += 2) {
      if (mask.at<unsigned char>(y, x) != 0 && inner.at<unsigned char>(y, x) == 0)
        mixed.at<float>(y, x) = std::min(1.0f, mixed.at<float>(y, x) + 0.3f);
    }
  }
  const cv::Mat edgy =
      rim_seeds(mixed, mask, 0.5, distance_inside(mask), light, soft_silhouette(mask));
  cv::Mat lamp_side = outline.clone();
  lamp_side(cv::Rect(0, 0, c + 30, n)).setTo(0);
  EXPECT_GT(cv::countNonZero(edgy & lamp_side),
            cv::countNonZero(lamp_side) * 4 / 5);  // 2 / 5 without
}

// A bar 60 px tall: its left half a cylinder lying along it (a rim top and bottom, S rising
// inwards over a radius of 30 px), its right half a face of S = 0.6 ending in a cliff. Pictured
// (bgr) in a terracotta paint on grey paper.
struct Bar {
  cv::Mat mask, shading, bgr;
};

const cv::Vec3d kTerracotta(60, 110, 200);  // BGR at S = 1

cv::Vec3b paint(double s) { return cv::Vec3b(cv::Vec3d(kTerracotta * s)); }

Bar cylinder_and_cliff() {
  Bar b;
  b.mask = cv::Mat::zeros(80, 80, CV_8U);
  b.mask(cv::Rect(10, 10, 60, 60)).setTo(255);
  b.shading = cv::Mat(b.mask.size(), CV_32F, cv::Scalar(1));
  b.bgr = cv::Mat(b.mask.size(), CV_8UC3, cv::Scalar::all(200));
  for (int y = 10; y < 70; ++y) {
    for (int x = 10; x < 70; ++x) {
      const double d = std::min(y - 10, 69 - y) + 0.5;  // px from the long sides
      const double t = 1 - d / 30;
      const double s = x < 40 ? std::sqrt(1 - t * t) : 0.6;
      b.shading.at<float>(y, x) = static_cast<float>(s);
      b.bgr.at<cv::Vec3b>(y, x) = paint(s);
    }
  }
  return b;
}

TEST(RimSeeds, ACliffBesideADarkerBackdropIsNoRim) {
  // Below the bar a cast shadow on the paper; the cliff's bottom pixels mix the face with it.
  Bar b = cylinder_and_cliff();
  b.bgr(cv::Rect(0, 70, 80, 10)).setTo(cv::Scalar::all(25));
  b.shading(cv::Rect(40, 69, 30, 1)).setTo(0.35);
  b.bgr(cv::Rect(40, 69, 30, 1)).setTo(cv::Scalar(40, 60, 100));
  const cv::Mat blind = rim_seeds(b.shading, b.mask, 0.5);
  const cv::Mat seen = rim_seeds(b.shading, b.mask, 0.5, {}, {0, 0, 1}, {}, b.bgr);
  const cv::Rect under_cliff(45, 70, 20, 1), under_cylinder(15, 70, 20, 1);
  EXPECT_EQ(cv::countNonZero(blind(under_cliff)), 20);  // read as a rim: 0.6 / 0.35 = 1.7
  EXPECT_EQ(cv::countNonZero(seen(under_cliff)), 0);
  // The cylinder's rim beside the shadow is still one, and so is its rim beside the paper.
  EXPECT_EQ(cv::countNonZero(seen(under_cylinder)), 20);
  EXPECT_EQ(cv::countNonZero(seen(cv::Rect(15, 9, 20, 1))), 20);
  EXPECT_EQ(cv::countNonZero(seen(cv::Rect(45, 9, 20, 1))), 0);
}

TEST(RimSeeds, TheObjectsOwnEdgeOutsideTheMaskIsNoBackdrop) {
  // A rim whose darkest pixels the mask left out: S 0.2 at the border, 0.4, then 0.45 inwards,
  // and beyond the border the paint at 0.1. Read one ring in (0.45 / 0.4) it would be no rim;
  // the pixel outside is the paint's own, so the border is read (0.45 / 0.2).
  Bar b = cylinder_and_cliff();
  for (int x = 10; x < 40; ++x) {
    const double s[] = {0.2, 0.4, 0.45, 0.45, 0.45, 0.45};
    for (int i = 0; i < 6; ++i) {
      b.shading.at<float>(10 + i, x) = static_cast<float>(s[i]);
      b.bgr.at<cv::Vec3b>(10 + i, x) = paint(s[i]);
    }
    b.bgr.at<cv::Vec3b>(9, x) = paint(0.1);
  }
  const cv::Rect above(15, 9, 20, 1);
  EXPECT_EQ(cv::countNonZero(rim_seeds(b.shading, b.mask, 0.5, {}, {0, 0, 1}, {}, b.bgr)(above)),
            20);
  // The same darkness in the paper's grey is the backdrop: the border may be mixing with it.
  b.bgr(cv::Rect(10, 9, 30, 1)).setTo(cv::Scalar::all(15));
  EXPECT_EQ(cv::countNonZero(rim_seeds(b.shading, b.mask, 0.5, {}, {0, 0, 1}, {}, b.bgr)(above)),
            0);
  // Lit paper, brighter than the border, darkens nothing: the border is read.
  b.bgr(cv::Rect(10, 9, 30, 1)).setTo(cv::Scalar::all(200));
  EXPECT_EQ(cv::countNonZero(rim_seeds(b.shading, b.mask, 0.5, {}, {0, 0, 1}, {}, b.bgr)(above)),
            20);
}

TEST(RimSeeds, OneStrayPixelDoesNotFlipTheOutline) {
  Bar b = cylinder_and_cliff();
  b.shading.at<float>(10, 55) = 0.2f;  // a dark speck on the cliff's edge: alone, a rim
  b.shading.at<float>(10, 25) = 0.6f;  // a bright one on the cylinder's rim: alone, a cliff
  const cv::Mat seeds = rim_seeds(b.shading, b.mask, 0.5);
  EXPECT_EQ(seeds.at<unsigned char>(9, 55), 0);
  EXPECT_EQ(seeds.at<unsigned char>(9, 25), 255);
  EXPECT_EQ(cv::countNonZero(seeds(cv::Rect(15, 9, 20, 1))), 20);
  EXPECT_EQ(cv::countNonZero(seeds(cv::Rect(45, 9, 20, 1))), 0);
}

TEST(RimSeeds, ACliffFacingTheLampIsNotInTheAttachedShadow) {
  // An upright cylinder of radius 40 cut off at its top and bottom (cliffs), lit 20 deg off the
  // axis from below. Near the bottom corners the probe 3 px in reaches the sides' dark pixels,
  // but the bottom faces the lamp: no attached shadow there.
  const double t = 20 * 3.14159265358979323846 / 180;
  const cv::Vec3d light(0, std::sin(t), std::cos(t));
  cv::Mat mask = cv::Mat::zeros(140, 120, CV_8U);
  mask(cv::Rect(20, 10, 80, 120)).setTo(255);
  cv::Mat shading(mask.size(), CV_32F, cv::Scalar(1));
  for (int y = 10; y < 130; ++y) {
    for (int x = 20; x < 100; ++x) {
      const double nx = (x - 59.5) / 40, nz = std::sqrt(std::max(0.0, 1 - nx * nx));
      shading.at<float>(y, x) = static_cast<float>(std::max(0.02, nz * light[2]));
    }
  }
  const cv::Mat seeds =
      rim_seeds(shading, mask, 0.5, distance_inside(mask), light, soft_silhouette(mask));
  EXPECT_EQ(seeds.at<unsigned char>(70, 19), 255);  // the sides are rims
  EXPECT_EQ(seeds.at<unsigned char>(70, 100), 255);
  EXPECT_LE(cv::countNonZero(seeds(cv::Rect(20, 130, 80, 1))), 8);
  EXPECT_EQ(cv::countNonZero(seeds(cv::Rect(30, 130, 60, 1))), 0);
}

TEST(ColorSfs, SampleDepthReadsTheGridAtFullResolutionPixels) {
  // Grid point j sits on pixel 2 j + 1 for a factor of 2: pixel 5 is grid 2, pixel 6 halfway.
  cv::Mat grid(4, 4, CV_32F);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) grid.at<float>(y, x) = static_cast<float>(10 * y + x);
  }
  EXPECT_DOUBLE_EQ(sample_depth(grid, {5, 3}, 2), 12.0);
  EXPECT_DOUBLE_EQ(sample_depth(grid, {6, 3}, 2), 12.5);
  EXPECT_DOUBLE_EQ(sample_depth(grid, {0, 0}, 2), 0.0);   // clamped at the edge
  EXPECT_DOUBLE_EQ(sample_depth(grid, {2, 1}, 1), 12.0);  // factor 1: the pixel itself
}

TEST(ColorSfs, SampleLabelMapsFullResolutionPixelsOntoTheGrid) {
  cv::Mat grid(3, 4, CV_8U);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x)
      grid.at<unsigned char>(y, x) = static_cast<unsigned char>(10 * y + x);
  }
  EXPECT_EQ(sample_label(grid, {5, 3}, 2), 12);
  EXPECT_EQ(sample_label(grid, {7, 5}, 2), 23);
  EXPECT_EQ(sample_label(grid, {9, 99}, 2), 23);  // beyond the grid: its last cell, never past it
  EXPECT_EQ(sample_label(grid, {2, 1}, 1), 12);
}

// Issue 11: the material label image is solved at sfs_downsample resolution and was indexed with
// full-resolution pixels (heap read past the end; valgrind: 1,214 errors on sphere-plate).
// A disc painted red on the left, blue on the right: every vertex takes its own half's paint.
TEST(ColorSfs, VertexMaterialsComeFromTheirOwnPixels) {
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(235, 235, 235));
  cv::circle(image, {160, 120}, 90, cv::Scalar(40, 40, 200), cv::FILLED);
  cv::Mat right = image(cv::Rect(160, 0, 160, 240));
  cv::Mat disc_right;
  cv::inRange(right, cv::Scalar(40, 40, 200), cv::Scalar(40, 40, 200), disc_right);
  right.setTo(cv::Scalar(200, 60, 40), disc_right);
  Params params;
  params.mode = "color-sfs";
  params.sfs_downsample = 4;
  const Reconstruction r = reconstruct(image, params);
  ASSERT_EQ(r.clusters.label.size(), r.pixels.size());
  ASSERT_GE(r.clusters.sizes.size(), 2u);
  int left_label = -1, right_label = -1, wrong = 0, counted = 0;
  for (std::size_t i = 0; i < r.pixels.size(); ++i) {
    const cv::Point p = r.pixels[i];
    if (std::abs(p.x - 160) < 12 || std::hypot(p.x - 160, p.y - 120) > 80) continue;  // borders
    int& expected = p.x < 160 ? left_label : right_label;
    if (expected < 0) expected = r.clusters.label[i];
    wrong += r.clusters.label[i] != expected;
    ++counted;
  }
  EXPECT_GT(counted, 50);
  EXPECT_NE(left_label, right_label);
  EXPECT_EQ(wrong, 0);
}

TEST(RimSeeds, APartWithNoRimIsSeededAllRound) {
  cv::Mat mask = cv::Mat::zeros(30, 60, CV_8U);
  mask(cv::Rect(10, 10, 40, 10)).setTo(255);
  const cv::Mat shading(mask.size(), CV_32F, cv::Scalar(1));
  const cv::Mat seeds = rim_seeds(shading, mask, 0.35);
  EXPECT_EQ(seeds.at<unsigned char>(15, 9), 255);
  EXPECT_EQ(seeds.at<unsigned char>(15, 50), 255);
  EXPECT_EQ(seeds.at<unsigned char>(20, 30), 255);
}

TEST(RimSeeds, APlateWhoseEdgeReadsAsARimInOnePlaceIsSeededAllRound) {
  // A flat plate (S = 1) whose top edge rises like a rim along `stretch` px: a blurred edge pixel
  // between the paper and the plate reads that way through a kiosk camera. Its outline is 96 px.
  cv::Mat mask = cv::Mat::zeros(30, 60, CV_8U);
  mask(cv::Rect(10, 10, 40, 10)).setTo(255);
  auto seeds_with_rim = [&](int stretch) {
    cv::Mat shading(mask.size(), CV_32F, cv::Scalar(1));
    for (int y = 10; y < 20; ++y) {
      const double d = y - 10 + 0.5;  // px from the top edge
      shading(cv::Rect(20, y, stretch, 1)).setTo(std::min(1.0, std::sqrt(2 * d / 10.0)));
    }
    return rim_seeds(shading, mask, 0.35);
  };
  const cv::Mat little = seeds_with_rim(6);  // a sixteenth of the outline
  EXPECT_EQ(little.at<unsigned char>(9, 22), 255);
  EXPECT_EQ(little.at<unsigned char>(15, 9), 255);
  EXPECT_EQ(little.at<unsigned char>(15, 50), 255);
  EXPECT_EQ(little.at<unsigned char>(20, 30), 255);
  const cv::Mat more = seeds_with_rim(16);  // a sixth: a body with a rim and cliffs
  EXPECT_EQ(more.at<unsigned char>(9, 30), 255);
  EXPECT_EQ(more.at<unsigned char>(15, 9), 0);
  EXPECT_EQ(more.at<unsigned char>(15, 50), 0);
  EXPECT_EQ(more.at<unsigned char>(20, 30), 0);
}

}  // namespace
}  // namespace shadescan
