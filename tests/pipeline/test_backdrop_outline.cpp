// The backdrop outline on kiosk pictures (synth/capture.hpp): a cast shadow is not object,
// every object is found, holes and objects at the frame's edge are kept, white and black
// objects on grey paper are found, and a reference frame of the empty backdrop serves as well
// as the border.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "pipeline/backdrop/backdrop_outline.hpp"
#include "pipeline/paper/outline.hpp"
#include "pipeline/reconstruct.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

double iou(const cv::Mat& a, const cv::Mat& b) {
  return double(cv::countNonZero(a & b)) / cv::countNonZero(a | b);
}

// A kiosk with a long shadow: lamp 25 deg off the axis, from the right.
synth::Scene shadowed(const std::string& name) {
  synth::KioskCapture k;
  k.lamp_tilt_deg = 25;
  k.lamp_azimuth_deg = 0;
  k.paper = synth::paper_colour("light-grey");
  return synth::kiosk_capture(synth::make_scene(name), k);
}

Params backdrop_params() {
  Params p;
  p.outline = "backdrop";
  return p;
}

TEST(BackdropOutline, TheCastShadowIsNotObject) {
  const synth::Scene s = shadowed("two-objects");
  const cv::Mat shadow = synth::cast_shadow(s.depth, 25, 0) & ~s.mask;
  ASSERT_GT(cv::countNonZero(shadow), 1000);  // the scene has a shadow worth the name
  const cv::Mat mask = backdrop_mask(s.image, backdrop_from_border(s.image), backdrop_params());
  EXPECT_GT(iou(mask, s.mask), 0.95);
  // Of the shadow's pixels a rim's width from the objects, almost none are taken.
  cv::Mat near;
  cv::dilate(s.mask, near, cv::Mat(), cv::Point(-1, -1), 3);
  const cv::Mat far_shadow = shadow & ~near;
  EXPECT_LT(cv::countNonZero(mask & far_shadow), 0.01 * cv::countNonZero(far_shadow));
  // The paper's outline, for comparison, closes around some of it.
  const Outline canny = find_outline(s.image, Params{});
  EXPECT_GT(iou(mask, s.mask), iou(canny.mask, s.mask));
}

TEST(BackdropOutline, EveryObjectIsItsOwnComponent) {
  const synth::Scene s = shadowed("two-objects");
  Params p;
  p.mode = "color-sfs";  // whose outline is backdrop, with every object kept
  const Reconstruction r = reconstruct(s.image, p);
  ASSERT_EQ(r.outline.components.size(), 2u);
  const auto objects = summarise_objects(r.outline);
  EXPECT_GT(objects[0].area, objects[1].area);
  EXPECT_GT(objects[1].area, 0.05 * s.image.total());
  // Left object (x < 320) and right object apart.
  EXPECT_NE(objects[0].bounds.x < 320, objects[1].bounds.x < 320);
}

// Grey paper with a fall-off, and on it: a white disc, a black square, a red ring (its hole
// shows the paper) and a green block cut by the frame's right edge.
cv::Mat paper_with_objects(cv::Mat* truth) {
  cv::Mat img(480, 640, CV_8UC3);
  for (int row = 0; row < 480; ++row)
    for (int col = 0; col < 640; ++col) {
      const double g = 190 - 40.0 *
                                 ((col - 200.0) * (col - 200.0) + (row - 150.0) * (row - 150.0)) /
                                 (640.0 * 640.0);
      img.at<cv::Vec3b>(row, col) = cv::Vec3b::all(cv::saturate_cast<unsigned char>(g));
    }
  *truth = cv::Mat::zeros(480, 640, CV_8U);
  const auto put = [&](auto draw) {
    draw(img, true);
    draw(*truth, false);
  };
  put([](cv::Mat& m, bool colour) {
    cv::circle(m, {140, 140}, 60, colour ? cv::Scalar(250, 250, 250) : cv::Scalar(255), cv::FILLED);
  });
  put([](cv::Mat& m, bool colour) {
    cv::rectangle(m, cv::Rect(330, 80, 90, 90), colour ? cv::Scalar(20, 20, 20) : cv::Scalar(255),
                  cv::FILLED);
  });
  put([](cv::Mat& m, bool colour) {
    cv::circle(m, {200, 340}, 80, colour ? cv::Scalar(40, 40, 200) : cv::Scalar(255), 40);
  });
  put([](cv::Mat& m, bool colour) {
    cv::rectangle(m, cv::Rect(560, 300, 80, 100),
                  colour ? cv::Scalar(40, 180, 40) : cv::Scalar(255), cv::FILLED);
  });
  return img;
}

TEST(BackdropOutline, WhiteBlackHoledAndEdgeObjectsAreKept) {
  cv::Mat truth;
  const cv::Mat img = paper_with_objects(&truth);
  const cv::Mat mask = backdrop_mask(img, backdrop_from_border(img), backdrop_params());
  EXPECT_GT(iou(mask, truth), 0.97);
  EXPECT_EQ(mask.at<unsigned char>(340, 200), 0);    // the ring's hole is backdrop
  EXPECT_EQ(mask.at<unsigned char>(350, 639), 255);  // the block at the right edge is object
  Params p = backdrop_params();
  p.max_objects = 0;
  const Outline o = outline_from_mask(mask, p);
  EXPECT_EQ(o.components.size(), 4u);
  std::size_t holes = 0;
  for (const auto& c : o.components) holes += c.holes.size();
  EXPECT_EQ(holes, 1u);
}

// A red ring on grey paper, its hole of the paper's colour at `share` of the paper's brightness.
cv::Mat ring_with_darker_hole(double share) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar::all(190));
  cv::circle(img, {320, 240}, 70, cv::Scalar::all(190 * share), cv::FILLED);
  cv::circle(img, {320, 240}, 100, cv::Scalar(40, 40, 200), 60);
  return img;
}

TEST(BackdropOutline, AHoleInTheObjectsShadowIsKeptAPaintedPatchFilled) {
  // 0.3 of the paper: the paper between an animal's legs in its own shadow (the ambient share).
  const cv::Mat shadowed = ring_with_darker_hole(0.3);
  EXPECT_EQ(backdrop_mask(shadowed, backdrop_from_border(shadowed), backdrop_params())
                .at<unsigned char>(240, 320),
            0);
  // 0.8: a patch of the paper's colour painted on the object, shaded by its slope.
  const cv::Mat painted = ring_with_darker_hole(0.8);
  EXPECT_EQ(backdrop_mask(painted, backdrop_from_border(painted), backdrop_params())
                .at<unsigned char>(240, 320),
            255);
}

// A red ring on grey paper (190) round a disc of the paper's colour lit from above, from `top`
// of the paper's brightness at its top to `bottom` at its bottom: a white patch on a face
// turning from the lamp.
cv::Mat ring_round_pale_patch(double top, double bottom) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar::all(190));
  for (int row = 170; row <= 310; ++row)
    for (int col = 250; col <= 390; ++col)
      if (std::hypot(col - 320.0, row - 240.0) <= 70)
        img.at<cv::Vec3b>(row, col) = cv::Vec3b::all(
            cv::saturate_cast<unsigned char>(190 * (top + (bottom - top) * (row - 170) / 140.0)));
  cv::circle(img, {320, 240}, 100, cv::Scalar(40, 40, 200), 60);
  return img;
}

// A white ring (240) whose inner rim darkens smoothly to 200, round a hole of radius 40 where
// the paper reads 175: the rim's last pixels read as paper, and the step to the paper lies
// inside what the colour test leaves as backdrop.
cv::Mat white_ring_with_a_dark_rim() {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar::all(190));
  for (int row = 100; row <= 380; ++row)
    for (int col = 180; col <= 460; ++col) {
      const double r = std::hypot(col - 320.0, row - 240.0);
      if (r > 130) continue;
      const double v = r < 40 ? 175 : r < 48 ? 200 + 5 * (r - 40) : 240;
      img.at<cv::Vec3b>(row, col) = cv::Vec3b::all(cv::saturate_cast<unsigned char>(v));
    }
  return img;
}

// The holes of every object the outline finds in `mask`: how many, and their area in px.
struct Holes {
  int count = 0;
  double area = 0;
};

Holes holes_of(const cv::Mat& mask) {
  Params p = backdrop_params();
  p.max_objects = 0;
  Holes out;
  for (const auto& c : outline_from_mask(mask, p).components) {
    for (const auto& h : c.holes) {
      ++out.count;
      out.area += cv::contourArea(h);
    }
  }
  return out;
}

TEST(BackdropOutline, APalePatchIsNoHoleThePaperSeenThroughIs) {
  const cv::Mat patch = ring_round_pale_patch(1.25, 0.9);
  const cv::Mat mask = backdrop_mask(patch, backdrop_from_border(patch), backdrop_params());
  EXPECT_EQ(mask.at<unsigned char>(300, 320), 255);  // the patch's part that reads as paper
  EXPECT_EQ(holes_of(mask).count, 0);
  // Nor is one lit like the paper all over, whose brightness changes across it as a face's
  // shading does (0.15 of the paper's), where the paper seen through a hole is flat.
  const cv::Mat shaded = ring_round_pale_patch(1.05, 0.9);
  EXPECT_EQ(backdrop_mask(shaded, backdrop_from_border(shaded), backdrop_params())
                .at<unsigned char>(240, 320),
            255);
  // A hole in the object's soft shadow, darkening across it, is still a hole.
  const cv::Mat shadow = ring_round_pale_patch(0.45, 0.3);
  EXPECT_EQ(backdrop_mask(shadow, backdrop_from_border(shadow), backdrop_params())
                .at<unsigned char>(240, 320),
            0);
  // Lit like the paper and as flat: the paper seen through, a hole.
  const cv::Mat flat = ring_round_pale_patch(1.0, 1.0);
  EXPECT_EQ(backdrop_mask(flat, backdrop_from_border(flat), backdrop_params())
                .at<unsigned char>(240, 320),
            0);
  // The paper seen through a white ring is a hole, though the ring's rim passes into it
  // without a step.
  const cv::Mat ring = white_ring_with_a_dark_rim();
  const cv::Mat holed = backdrop_mask(ring, backdrop_from_border(ring), backdrop_params());
  EXPECT_EQ(holed.at<unsigned char>(240, 320), 0);
  EXPECT_EQ(holes_of(holed).count, 1);
  // So is the paper seen through a wide white frame, lit like the paper round it: the frame's
  // edge spills into too few of the hole's pixels for the step inside to count, and the step
  // at the hole's border keeps it.
  cv::Mat sharp(600, 800, CV_8UC3, cv::Scalar::all(190));
  cv::rectangle(sharp, cv::Rect(20, 20, 760, 560), cv::Scalar::all(240), cv::FILLED);
  cv::rectangle(sharp, cv::Rect(50, 50, 700, 500), cv::Scalar::all(190), cv::FILLED);
  const cv::Mat through = backdrop_mask(sharp, backdrop_from_border(sharp), backdrop_params());
  EXPECT_EQ(through.at<unsigned char>(300, 400), 0);
  EXPECT_EQ(holes_of(through).count, 1);
}

// The patches scene through the kiosk camera, draws 7 and 12: the white patch's less lit part
// reads as the paper beside it (1,495 and 1,663 px of hole before is_painted_patch); draws 17
// and 41: all of it (3,300 px). A speck of a few px may stay.
TEST(BackdropOutline, TheWhitePatchOnTheKiosksPatchesDomeIsNoHole) {
  for (const int draw : {7, 12, 17, 41}) {
    const synth::Scene s =
        synth::kiosk_capture(synth::make_scene("patches"), synth::kiosk_for("patches", draw));
    const cv::Mat mask = backdrop_mask(s.image, backdrop_from_border(s.image), backdrop_params());
    EXPECT_LT(holes_of(mask).area, 50) << "draw " << draw;  // 1,495-3,300 px before
    EXPECT_GT(iou(mask, s.mask), 0.97) << "draw " << draw;
  }
}

TEST(BackdropOutline, AReferenceFrameOfTheEmptyBackdropServesAsTheBorderDoes) {
  synth::KioskCapture k;
  k.lamp_tilt_deg = 20;
  const synth::Scene clean = synth::make_scene("patches");
  const synth::Scene s = synth::kiosk_capture(clean, k);
  // The same kiosk with nothing on the backdrop, another seed's noise.
  synth::Scene empty = clean;
  empty.depth = cv::Mat::zeros(clean.depth.size(), CV_32F);
  empty.mask = cv::Mat::zeros(clean.mask.size(), CV_8U);
  empty.normal = cv::Mat(clean.depth.size(), CV_32FC3, cv::Scalar(0, 0, 1));
  k.seed += 7;
  const cv::Mat reference = synth::kiosk_capture(empty, k).image;
  const cv::Mat from_reference =
      backdrop_mask(s.image, backdrop_from_reference(reference, s.image), backdrop_params());
  EXPECT_GT(iou(from_reference, s.mask), 0.95);
  EXPECT_NO_THROW(reconstruct(s.image, backdrop_params(), {}, reference));
  try {
    reconstruct(s.image, backdrop_params(), {}, cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(200)));
    ADD_FAILURE() << "a background of another size was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::usage);
    EXPECT_NE(std::string(e.what()).find("background is 320x240"), std::string::npos) << e.what();
  }
}

TEST(BackdropOutline, ABareBackdropHasNoObject) {
  synth::Scene empty = synth::make_scene("vase");
  empty.depth.setTo(0);
  empty.mask.setTo(0);
  empty.normal.setTo(cv::Scalar(0, 0, 1));
  const cv::Mat frame = synth::kiosk_capture(empty, synth::kiosk_for("vase")).image;
  try {
    reconstruct(frame, backdrop_params());
    ADD_FAILURE() << "an object was found on the bare backdrop";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::no_object) << e.what();
  }
}

// Grey paper with a dim neutral disc of radius 100 px at the centre, shaded like a sphere
// (albedo times 0.15 + 0.85 n.L, the lamp at the camera or `lamp_x` of the way to the left), and
// its shadow offset to the lower right ending in a penumbra of ~6 px; sensor noise of sigma 2.
// albedo 0: the shadow alone.
cv::Mat neutral_scene(double albedo, double lamp_x = 0) {
  cv::Mat img(480, 640, CV_8UC3);
  cv::Mat noise(img.size(), CV_32FC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(2));
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const double shadow = std::clamp((std::hypot(x - 360.0, y - 250.0) - 95) / 6, 0.0, 1.0);
      cv::Vec3d p = cv::Vec3d(196, 200, 202) * (0.55 + 0.45 * shadow);
      const double r = std::hypot(x - 320.0, y - 240.0) / 100;
      if (albedo > 0 && r < 1) {
        const double nx = (x - 320.0) / 100, nz = std::sqrt(1 - r * r);
        const double lit = std::max(0.0, -nx * lamp_x + nz * std::sqrt(1 - lamp_x * lamp_x));
        p = cv::Vec3d::all(200 * albedo * (0.15 + 0.85 * lit));
      }
      const cv::Vec3f n = noise.at<cv::Vec3f>(y, x);
      for (int c = 0; c < 3; ++c)
        img.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<unsigned char>(p[c] + n[c]);
    }
  }
  return img;
}

// White, grey and dark grey objects on paper of their chromaticity are dim pixels of the
// paper's colour, as a shadow is; they end on the paper in a sharp step and are found, without
// the shadow that merges with them (the colour test alone found none of them).
TEST(BackdropOutline, NeutralObjectsAreFoundWithoutTheirShadow) {
  cv::Mat truth = cv::Mat::zeros(480, 640, CV_8U);
  cv::circle(truth, {320, 240}, 100, cv::Scalar(255), cv::FILLED);
  for (const double albedo : {0.97, 0.55, 0.3}) {
    const cv::Mat img = neutral_scene(albedo);
    const cv::Mat mask = backdrop_mask(img, backdrop_from_border(img), backdrop_params());
    EXPECT_GT(iou(mask, truth), 0.95) << "albedo " << albedo;
    Params p;
    p.mode = "color-sfs";
    const Reconstruction r = reconstruct(img, p);
    EXPECT_EQ(r.outline.components.size(), 1u) << "albedo " << albedo;
  }
}

// A dark grey sphere lit from the left: its shaded right half is darker than any shadow, and the
// colour test takes it for the object; the lit left half is dim paper colour, which the mask's
// shadow rule left out as the shadow of that half. Looked at whole, it is found whole.
TEST(BackdropOutline, ADarkGreyObjectIsFoundWhole) {
  cv::Mat truth = cv::Mat::zeros(480, 640, CV_8U);
  cv::circle(truth, {320, 240}, 100, cv::Scalar(255), cv::FILLED);
  const cv::Mat img = neutral_scene(0.3, 0.8);
  const BackdropModel backdrop = backdrop_from_border(img);
  const cv::Mat dark = object_pixels(img, backdrop) >= 192;  // object: of another colour or level
  ASSERT_GT(cv::countNonZero(dark & truth), 0.2 * cv::countNonZero(truth));  // the dark half
  ASSERT_LT(cv::countNonZero(dark & truth), 0.8 * cv::countNonZero(truth));
  const cv::Mat mask = backdrop_mask(img, backdrop, backdrop_params());
  EXPECT_GT(iou(mask, truth), 0.95);
}

// A shadow with nothing in the frame to cast it (an operator's arm over the kiosk) ends in a
// penumbra all round: it stays backdrop.
TEST(BackdropOutline, AFreeShadowIsNoObject) {
  const cv::Mat img = neutral_scene(0);
  const cv::Mat mask = backdrop_mask(img, backdrop_from_border(img), backdrop_params());
  EXPECT_EQ(cv::countNonZero(mask), 0);
}

// Half the border in shadow: the fitted brightness at the centre stays the lit paper's.
TEST(BackdropModel, AShadowAcrossTheBorderDoesNotPullTheFitDown) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar::all(200));
  img(cv::Rect(0, 240, 640, 240)).setTo(cv::Scalar::all(90));   // a shadow over the lower half
  img(cv::Rect(0, 240, 320, 240)).setTo(cv::Scalar::all(200));  // but not its left quarter
  const BackdropModel m = backdrop_from_border(img);
  EXPECT_NEAR(m.brightness.at<float>(100, 320), 200, 10);
  EXPECT_NEAR(m.chroma[0], 1 / 3.0, 1e-3);
}

}  // namespace
}  // namespace shadescan
