// The backdrop outline's rim bands (pipeline/backdrop/rim_bands.hpp): a dome of a paint close to
// the paper's colour, lit from the camera, is dark with the paper's chromaticity at its rim; the
// colour test stops short of it and the rim band gives it back. A cast shadow's soft edge is not
// taken, and on the kiosk captures the footprint is no worse.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pipeline/backdrop/backdrop_outline.hpp"
#include "pipeline/backdrop/half_coverage.hpp"
#include "pipeline/backdrop/rim_bands.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

constexpr double kCx = 200.3, kCy = 150.6, kRadius = 110.2;
const cv::Vec3d kPaper{0.8, 0.8, 0.8};
const cv::Vec3d kCream{0.70, 0.82, 0.90};  // BGR: a warm white, close to grey paper's colour

// A hemisphere of `paint` lit from the camera (V = paint n_z) on the paper, each pixel the mean
// of 4 x 4 samples; `truth` gets the pixels at least half covered. With `shadow`, the paper right
// of the dome lies in a cast shadow (a third of the light) with a penumbra of sigma 3 px.
cv::Mat dome(cv::Mat* truth, bool shadow = false) {
  const cv::Size size(400, 300);
  cv::Mat light(size, CV_32FC3, cv::Scalar(1, 1, 1));
  if (shadow) {
    // The shadow's light is the room's, a little bluer than the lamp's: its paper's colour is off
    // the lit paper's by more than the floor of its own sum and less than the lit paper's, so
    // the test with the pixel's floor calls it object, and only its soft edge keeps it out.
    light(cv::Rect(int(kCx), 40, 170, 220)).setTo(cv::Scalar(0.35, 1 / 3.0, 0.323));
    cv::GaussianBlur(light, light, {0, 0}, 3);
  }
  cv::Mat img(size, CV_8UC3), half(size, CV_8U);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      cv::Vec3d sum(0, 0, 0);
      int inside = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const double r =
              std::hypot(x - 0.5 + (sx + 0.5) / 4 - kCx, y - 0.5 + (sy + 0.5) / 4 - kCy);
          if (r < kRadius) {
            ++inside;
            sum += kCream * std::sqrt(1 - (r / kRadius) * (r / kRadius));
          } else {
            sum += kPaper.mul(cv::Vec3d(light.at<cv::Vec3f>(y, x)));
          }
        }
      for (int c = 0; c < 3; ++c)
        img.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<unsigned char>(255 * sum[c] / 16);
      half.at<unsigned char>(y, x) = inside >= 8 ? 255 : 0;
    }
  }
  *truth = half;
  return img;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  return double(cv::countNonZero(a & b)) / cv::countNonZero(a | b);
}

cv::Mat mean3(const cv::Mat& bgr) {
  cv::Mat out;
  cv::blur(bgr, out, {3, 3});
  return out;
}

Params backdrop_params() {
  Params p;
  p.outline = "backdrop";
  p.max_objects = 0;
  return p;
}

TEST(RimBands, TheDarkRimOfAPaintLikeThePaperIsGivenBack) {
  cv::Mat truth;
  const cv::Mat img = dome(&truth);
  const BackdropModel backdrop = backdrop_from_border(img);
  const cv::Mat by_colour = backdrop_mask(img, backdrop, backdrop_params());
  const cv::Mat with_rim = with_rim_bands(by_colour, img, mean3(img), backdrop);
  // The colour test stops a few px inside the rim: a ring of ~2,600 px missed (IoU 0.93).
  EXPECT_GT(cv::countNonZero(truth & ~by_colour), 2000);
  EXPECT_LT(iou(by_colour, truth), 0.95);
  // The band gives most of the ring back (~500 px left, the half-covered ones the edge at half
  // coverage then places), and nothing of the paper with it.
  EXPECT_LT(cv::countNonZero(truth & ~with_rim), 700);
  EXPECT_LT(cv::countNonZero(with_rim & ~truth), 100);
  EXPECT_GT(iou(at_half_coverage(img, with_rim), truth), 0.99);
  // And the stage uses it: its footprint is the truth's to within the half pixels.
  EXPECT_GT(iou(backdrop_outline(img, backdrop, backdrop_params()).mask, truth), 0.99);
}

TEST(RimBands, ACastShadowsSoftEdgeIsNotTaken) {
  cv::Mat truth;
  const cv::Mat img = dome(&truth, true);
  const BackdropModel backdrop = backdrop_from_border(img);
  const cv::Mat by_colour = backdrop_mask(img, backdrop, backdrop_params());
  const cv::Mat with_rim = with_rim_bands(by_colour, img, mean3(img), backdrop);
  // One band runs round the dome. Along the lit paper (left) it is given back; beside the
  // shadow (right) the dome's rim is as dark as the shadow, no step: no shadow pixel is taken.
  const cv::Rect left(0, 0, int(kCx), 300), shadowed(int(kCx) + 20, 0, 180, 300);
  ASSERT_GT(cv::countNonZero((truth & ~by_colour)(left)), 1000);  // ~1,300
  EXPECT_LT(cv::countNonZero((truth & ~with_rim)(left)), 450);    // ~300
  EXPECT_EQ(cv::countNonZero((with_rim & ~by_colour & ~truth)(shadowed)), 0);
  EXPECT_LT(cv::countNonZero((with_rim & ~truth)), 100);
}

TEST(RimBands, KioskFootprintsAreNoWorse) {
  for (const char* name : {"sphere-plate", "lettered-dome", "vase", "two-objects", "patches"}) {
    const synth::Scene s = synth::kiosk_capture(synth::make_scene(name), synth::kiosk_for(name));
    const BackdropModel backdrop = backdrop_from_border(s.image);
    const cv::Mat by_colour = backdrop_mask(s.image, backdrop, backdrop_params());
    const double without = iou(at_half_coverage(s.image, by_colour), s.mask);
    const double with =
        iou(at_half_coverage(s.image, with_rim_bands(by_colour, s.image, mean3(s.image), backdrop)),
            s.mask);
    EXPECT_GE(with, without - 0.001) << name;
    EXPECT_GT(with, 0.95) << name;
  }
}

}  // namespace
}  // namespace shadescan
