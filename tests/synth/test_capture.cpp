// The kiosk capture model: the truth stays the clean scene's, the lamp's shadow falls where
// geometry puts it, the frame is darker towards the corners away from the lamp, the picture is
// noisy and compressed, and each benchmark scene gets its own kiosk.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <set>

#include "base/error.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"

namespace shadescan::synth {
namespace {

double mean_grey(const cv::Mat& bgr, const cv::Rect& r) {
  const cv::Scalar m = cv::mean(bgr(r));
  return (m[0] + m[1] + m[2]) / 3;
}

KioskCapture noiseless() {
  KioskCapture k;
  k.noise_sigma = 0;
  k.jpeg_quality = 0;
  k.texture = 0;
  return k;
}

// The number of distinct colours among the backdrop's pixels.
std::size_t backdrop_colours(const Scene& s) {
  std::set<int> colours;
  for (int y = 0; y < s.image.rows; ++y)
    for (int x = 0; x < s.image.cols; ++x)
      if (s.mask.at<unsigned char>(y, x) == 0) {
        const cv::Vec3b p = s.image.at<cv::Vec3b>(y, x);
        colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
      }
  return colours.size();
}

TEST(KioskCapture, EveryPartSwitchedOffLeavesAPlainBackdrop) {
  const Scene clean = make_scene("sphere-plate");
  const KioskCapture k = kiosk_for("sphere-plate");
  const KioskCapture off = without(k, kiosk_part_names());
  EXPECT_EQ(off.lamp_tilt_deg, 0);
  EXPECT_EQ(off.ambient, 0);
  EXPECT_EQ(off.contact, 0);
  EXPECT_EQ(off.noise_sigma, 0);
  EXPECT_EQ(off.jpeg_quality, 0);
  EXPECT_EQ(off.paper, k.paper);  // the paper's colour is not a part: it stays
  // No shadow, fall-off, vignetting, texture, noise or JPEG: one colour, the paper's, all over.
  EXPECT_EQ(backdrop_colours(kiosk_capture(clean, off)), 1u);
  EXPECT_GT(backdrop_colours(kiosk_capture(clean, k)), 1000u);
  // One part back on is seen on the backdrop: the lamp's tilt casts the plate's shadow on it.
  std::vector<std::string> all_but_tilt;
  for (const auto& part : kiosk_part_names())
    if (part != "tilt") all_but_tilt.push_back(part);
  EXPECT_GT(backdrop_colours(kiosk_capture(clean, without(k, all_but_tilt))), 1u);
  // Switching off "ambient" takes the contact darkening with it; "contact" alone leaves ambient.
  EXPECT_EQ(without(k, {"ambient"}).contact, 0);
  EXPECT_EQ(without(k, {"contact"}).ambient, k.ambient);
  EXPECT_THROW(without(k, {"noise", "fog"}), Error);
}

TEST(KioskCapture, TheTruthIsTheCleanScenes) {
  const Scene clean = make_scene("two-objects");
  const Scene kiosk = kiosk_capture(clean, kiosk_for("two-objects"));
  EXPECT_EQ(cv::norm(kiosk.depth, clean.depth, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(kiosk.mask, clean.mask, cv::NORM_INF), 0);
  EXPECT_EQ(kiosk.image.size(), clean.image.size());
  EXPECT_EQ(kiosk.image.type(), CV_8UC3);
  EXPECT_GT(cv::norm(kiosk.image, clean.image, cv::NORM_L1) / clean.image.total(), 20.0);
}

// A box 50 px tall, lamp 20 deg off the axis from the right: its shadow on the backdrop reaches
// 50 tan(20 deg) = 18.2 px to the left of the box, and none falls on the right.
TEST(CastShadow, ReachesHeightTimesTheTangentOfTheTiltAwayFromTheLamp) {
  cv::Mat depth = cv::Mat::zeros(100, 200, CV_32F);
  depth(cv::Rect(100, 40, 20, 20)).setTo(50);
  const cv::Mat shadow = cast_shadow(depth, 20, 0);
  const auto* row = shadow.ptr<unsigned char>(50);
  int reach = 0;
  for (int x = 99; x >= 0 && row[x]; --x) ++reach;
  EXPECT_NEAR(reach, 50 * std::tan(20 * std::numbers::pi / 180), 1.0);
  EXPECT_EQ(cv::countNonZero(shadow(cv::Rect(121, 0, 79, 100))), 0);
  EXPECT_EQ(cv::countNonZero(shadow(cv::Rect(100, 40, 20, 20))), 0);  // the top is lit
  EXPECT_EQ(cv::countNonZero(cast_shadow(depth, 0, 0)), 0);  // a lamp on the axis: no shadow
}

TEST(KioskCapture, TheBackdropIsDarkerInTheShadowAndAtTheCornersAwayFromTheLamp) {
  KioskCapture k = noiseless();
  k.lamp_tilt_deg = 25;
  k.lamp_azimuth_deg = 0;  // the lamp is to the right
  k.ambient = 0.3;
  const Scene kiosk = kiosk_capture(make_scene("two-objects"), k);
  // Left of the green hemisphere (centre x ~ 190, radius ~ 91): in its shadow; right of it: lit.
  const double shadowed = mean_grey(kiosk.image, {92, 236, 4, 8});
  const double lit = mean_grey(kiosk.image, {290, 236, 4, 8});
  EXPECT_LT(shadowed, 0.8 * lit) << shadowed << " vs " << lit;
  // Fall-off and vignetting: the left corners, away from the lamp, are darker than the right ones.
  EXPECT_LT(mean_grey(kiosk.image, {0, 0, 20, 20}), mean_grey(kiosk.image, {620, 0, 20, 20}) - 10);
  // The centre of the backdrop comes out near 225 of 255 (auto exposure), not saturated.
  const double top_middle = mean_grey(kiosk.image, {310, 5, 20, 10});
  EXPECT_GT(top_middle, 170);
  EXPECT_LT(top_middle, 250);
}

TEST(KioskCapture, NoiseAndJpegFollowTheSeed) {
  const Scene clean = make_scene("vase");
  const KioskCapture a = kiosk_for("vase");
  KioskCapture b = a;
  b.seed += 1;
  const cv::Mat first = kiosk_capture(clean, a).image;
  EXPECT_EQ(cv::norm(first, kiosk_capture(clean, a).image, cv::NORM_INF), 0);
  const cv::Mat other = kiosk_capture(clean, b).image;
  EXPECT_GT(cv::norm(first, other, cv::NORM_INF), 0);
  // Sensor noise of sigma 2 over a flat patch of backdrop (and what JPEG leaves of it).
  cv::Mat grey;
  cv::cvtColor(first, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, sd;
  cv::meanStdDev(grey(cv::Rect(20, 200, 16, 16)), mean, sd);
  EXPECT_GT(sd[0], 0.3);
  EXPECT_LT(sd[0], 4.0);
}

TEST(KioskCapture, EachSceneHasItsOwnKioskWithinTheLimits) {
  std::set<std::string> papers;
  std::set<long> azimuths;
  for (const auto& name : scene_names()) {
    const KioskCapture k = kiosk_for(name);
    EXPECT_GE(k.lamp_tilt_deg, 10);
    EXPECT_LE(k.lamp_tilt_deg, 25);
    papers.insert(std::to_string(k.paper[0]) + std::to_string(k.paper[2]));
    azimuths.insert(std::lround(k.lamp_azimuth_deg));
  }
  EXPECT_GE(papers.size(), 2u);
  EXPECT_EQ(azimuths.size(), scene_names().size());
}

TEST(KioskCapture, AmountsOutsideTheirRangeAreUsageErrors) {
  const Scene clean = make_scene("vase", cv::Size(64, 48));
  for (auto change : std::initializer_list<void (*)(KioskCapture&)>{
           [](KioskCapture& k) { k.lamp_tilt_deg = 30; },
           [](KioskCapture& k) { k.lamp_tilt_deg = NAN; },
           [](KioskCapture& k) { k.ambient = -0.1; }, [](KioskCapture& k) { k.falloff = 1; },
           [](KioskCapture& k) { k.jpeg_quality = 101; },
           [](KioskCapture& k) {
             k.paper = {0, 0.5, 0.5};
           },
           [](KioskCapture& k) { k.noise_sigma = INFINITY; }}) {
    KioskCapture k;
    change(k);
    try {
      kiosk_capture(clean, k);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::usage) << e.what();
    }
  }
  EXPECT_THROW(paper_colour("pink"), Error);
}

}  // namespace
}  // namespace shadescan::synth
