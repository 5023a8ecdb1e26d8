// The backdrop outline's edge at half coverage (pipeline/backdrop/half_coverage.hpp): on an
// antialiased disc a mask a pixel too large or too small comes back to the pixels the disc
// covers at least half of; too little contrast, or the frame's edge, leaves the mask alone; and
// on kiosk pictures the stage's footprint is closer to the truth than the colour test's mask;
// on a frame of its own size the depth stages read no paper that the placed edge gave back.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pipeline/backdrop/backdrop_outline.hpp"
#include "pipeline/backdrop/half_coverage.hpp"
#include "pipeline/reconstruct.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"
#include "synth/surface.hpp"

namespace shadescan {
namespace {

constexpr double kCx = 100.4, kCy = 80.7, kRadius = 40.3;

// A disc of `object` on `backdrop`, each pixel the mean of 8 x 8 samples (a render's
// antialiasing); `covered` gets the pixels at least half covered.
cv::Mat disc(cv::Vec3b object, cv::Vec3b backdrop, cv::Mat* covered) {
  cv::Mat img(160, 200, CV_8UC3), half(160, 200, CV_8U);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      int inside = 0;
      for (int sy = 0; sy < 8; ++sy)
        for (int sx = 0; sx < 8; ++sx)
          inside +=
              std::hypot(x - 0.5 + (sx + 0.5) / 8 - kCx, y - 0.5 + (sy + 0.5) / 8 - kCy) < kRadius;
      const double a = inside / 64.0;
      for (int c = 0; c < 3; ++c)
        img.at<cv::Vec3b>(y, x)[c] =
            cv::saturate_cast<unsigned char>(a * object[c] + (1 - a) * backdrop[c]);
      half.at<unsigned char>(y, x) = inside >= 32 ? 255 : 0;
    }
  }
  if (covered) *covered = half;
  return img;
}

int differing(const cv::Mat& a, const cv::Mat& b) { return cv::countNonZero(a != b); }

TEST(HalfCoverage, AMaskAPixelOffEitherWayComesBackToTheHalfCoveredPixels) {
  cv::Mat truth;
  const cv::Mat img = disc({200, 60, 40}, {170, 180, 180}, &truth);
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::Mat halo, short_of;
  cv::dilate(truth, halo, k3);
  cv::erode(truth, short_of, k3);
  ASSERT_GT(differing(halo, truth), 200);  // a whole ring of pixels
  ASSERT_GT(differing(short_of, truth), 200);
  // Only pixels the disc's edge passes close to their centre may go either way: a handful on a
  // circle of 250 px (the sides are read close to the edge, where the mixed ring pulls them
  // together a little).
  EXPECT_LE(differing(at_half_coverage(img, halo), truth), 10);
  EXPECT_LE(differing(at_half_coverage(img, short_of), truth), 10);
  EXPECT_LE(differing(at_half_coverage(img, truth), truth), 10);
}

TEST(HalfCoverage, ADarkRimAgainstLightPaperIsObjectWhereItCoversHalf) {
  // The edge pixels of a dark object: darker than the paper as a shadow is, which a colour test
  // leaves out.
  cv::Mat truth;
  const cv::Mat img = disc({30, 30, 35}, {200, 205, 205}, &truth);
  cv::Mat short_of;
  cv::erode(truth, short_of, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  EXPECT_LE(differing(at_half_coverage(img, short_of), truth), 10);
}

TEST(HalfCoverage, TooLittleContrastOrTheFramesEdgeLeavesTheMaskAsItIs) {
  cv::Mat truth;
  const cv::Mat faint = disc({176, 184, 186}, {170, 180, 180}, &truth);  // 8 levels apart
  cv::Mat halo;
  cv::dilate(truth, halo, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  EXPECT_EQ(differing(at_half_coverage(faint, halo), halo), 0);
  // An object cut by the frame: its pixels along the frame's edge are not an edge to place.
  cv::Mat img(60, 80, CV_8UC3, cv::Scalar(170, 180, 180)), mask = cv::Mat::zeros(60, 80, CV_8U);
  img(cv::Rect(0, 10, 30, 40)).setTo(cv::Scalar(200, 60, 40));
  mask(cv::Rect(0, 10, 30, 40)).setTo(255);
  EXPECT_EQ(differing(at_half_coverage(img, mask), mask), 0);
}

TEST(HalfCoverage, TheKioskFootprintIsCloserToTheTruthThanTheColourTest) {
  Params p;
  p.outline = "backdrop";
  p.max_objects = 0;
  const auto iou = [](const cv::Mat& a, const cv::Mat& b) {
    return double(cv::countNonZero(a & b)) / cv::countNonZero(a | b);
  };
  for (const char* name : {"lettered-dome", "patches", "two-objects"}) {
    const synth::Scene s = synth::kiosk_capture(synth::make_scene(name), synth::kiosk_for(name));
    const BackdropModel backdrop = backdrop_from_border(s.image);
    const double by_colour = iou(backdrop_mask(s.image, backdrop, p), s.mask);
    const Outline outline = backdrop_outline(s.image, backdrop, p);
    // Measured: 0.994 -> 0.998, 0.990 -> 0.997, 0.985 -> 0.996.
    EXPECT_GT(iou(outline.mask, s.mask), by_colour + 0.003) << name;
    EXPECT_GT(iou(outline.mask, s.mask), 0.99) << name;
    // The depth stages still read the colour test's pixels.
    EXPECT_EQ(cv::countNonZero(outline.read_mask != backdrop_mask(s.image, backdrop, p)), 0)
        << name;
  }
}

// A terracotta block on grey paper through JPEG at the kiosk's quality: its subsampled chroma
// tints the paper's row above the top edge with the block's colour at the paper's brightness.
cv::Mat block_through_jpeg() {
  cv::Mat img(160, 200, CV_8UC3, cv::Scalar(186, 186, 186));
  img(cv::Rect(50, 64, 100, 64)).setTo(cv::Scalar(53, 93, 168));
  synth::compress_jpeg(img, 85);
  return img;
}

TEST(HalfCoverage, TheDepthStagesDoNotReadPaperThatJpegTintedBesideAnEdge) {
  const cv::Mat img = block_through_jpeg();
  Params p;
  p.outline = "backdrop";
  p.max_objects = 0;
  const BackdropModel backdrop = backdrop_from_border(img);
  const cv::Rect above(0, 0, img.cols, 64), block(50, 64, 100, 64);
  Outline outline = backdrop_outline(img, backdrop, p);
  // The colour test takes that row (measured: 98 of its 100 pixels), the placed edge does not.
  ASSERT_GT(cv::countNonZero(outline.read_mask(above)), 40);
  EXPECT_EQ(cv::countNonZero(outline.mask(above)), 0);
  read_within_the_edge(outline);
  EXPECT_EQ(cv::countNonZero(pixels_read(outline)(above)), 0);
  EXPECT_EQ(cv::countNonZero(pixels_read(outline)(block)), 100 * 64);  // the block read whole
}

TEST(HalfCoverage, AFrameOfItsOwnSizeIsReadWithinThePlacedEdge) {
  Params p;
  p.mode = "color-sfs";
  const Reconstruction r = reconstruct(block_through_jpeg(), p);
  ASSERT_EQ(r.work_factor, 1);
  EXPECT_EQ(cv::countNonZero(pixels_read(r.outline)(cv::Rect(0, 0, 200, 64))), 0);
  EXPECT_EQ(cv::countNonZero(pixels_read(r.outline)(cv::Rect(50, 64, 100, 64))), 100 * 64);
}

}  // namespace
}  // namespace shadescan
