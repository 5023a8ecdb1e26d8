// The work frame (pipeline/work_frame.hpp): a frame above work_pixels is reduced by a whole
// factor for the backdrop outline, whose edge is then placed on the frame's own pixels; the
// stages' grids count work pixels; the model stays in the frame's pixels.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "pipeline/backdrop/backdrop_model.hpp"
#include "pipeline/backdrop/backdrop_outline.hpp"
#include "pipeline/modes.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/work_frame.hpp"
#include "synth/capture.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

double iou(const cv::Mat& a, const cv::Mat& b) {
  return double(cv::countNonZero(a & b)) / cv::countNonZero(a | b);
}

TEST(WorkFrame, TheFactorIsTheLeastThatFitsTheCap) {
  EXPECT_EQ(work_factor({640, 480}, 640 * 480), 1);
  EXPECT_EQ(work_factor({641, 480}, 640 * 480), 2);
  EXPECT_EQ(work_factor({1280, 720}, 640 * 480), 2);   // 640 x 360
  EXPECT_EQ(work_factor({1920, 1080}, 640 * 480), 3);  // 960 x 540 is 518 400
  EXPECT_EQ(work_factor({3840, 2160}, 640 * 480), 6);
  EXPECT_EQ(work_factor({1920, 1080}, 0), 1);  // no cap
  EXPECT_EQ(work_factor({5, 3}, 1), 3);        // never past a side of one pixel
}

TEST(WorkFrame, AWorkPixelIsTheMeanOfItsBlock) {
  cv::Mat image(5, 7, CV_8UC3);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) image.at<cv::Vec3b>(y, x) = {uchar(10 * x), uchar(10 * y), 200};
  const cv::Mat work = reduce_frame(image, 2);
  ASSERT_EQ(work.size(), cv::Size(3, 2));  // the last column and row are left out
  EXPECT_EQ(work.at<cv::Vec3b>(0, 0), cv::Vec3b(5, 5, 200));
  EXPECT_EQ(work.at<cv::Vec3b>(1, 2), cv::Vec3b(45, 25, 200));
  EXPECT_EQ(reduce_frame(image, 1).data, image.data);  // f = 1 is the frame itself
}

TEST(WorkFrame, TheReductionIsOpenCvsAreaMean) {
  cv::Mat image(1080, 1920, CV_8UC3), grey(97, 131, CV_8U);
  cv::randu(image, 0, 256);
  cv::randu(grey, 0, 256);
  for (const cv::Mat& m : {image, grey}) {
    // From f = 4 on, an even f's exact halves round up here and to even in OpenCV's float path.
    for (int f : {2, 3, 5}) {
      const cv::Size work(m.cols / f, m.rows / f);
      cv::Mat expected;
      cv::resize(m(cv::Rect(0, 0, work.width * f, work.height * f)), expected, work, 0, 0,
                 cv::INTER_AREA);
      EXPECT_EQ(cv::norm(reduce_frame(m, f), expected, cv::NORM_INF), 0) << f << " " << m.size();
    }
  }
}

TEST(WorkFrame, TheStagesGridsCountWorkPixels) {
  Params p;
  p.sfs_downsample = 2;
  const Params g = on_work_grid(p, 3);
  EXPECT_EQ(g.grid_step, 30);
  EXPECT_EQ(g.sfs_downsample, 6);
  EXPECT_EQ(g.dp_epsilon, p.dp_epsilon);  // the outline keeps the frame's precision
}

TEST(WorkFrame, TheModesDecideByDefault) {
  Params p;
  EXPECT_EQ(p.work_pixels, Params::auto_work_pixels);
  EXPECT_EQ(resolve_params(p).work_pixels, 0);  // the paper's modes: every pixel
  p.mode = "color-sfs";
  EXPECT_EQ(resolve_params(p).work_pixels, 640 * 480);
  p.mode = "inflation";
  EXPECT_EQ(resolve_params(p).work_pixels, 640 * 480);
  set_param(p, "work_pixels", "0");
  EXPECT_EQ(resolve_params(p).work_pixels, 0);
  set_param(p, "work_pixels", "auto");
  EXPECT_EQ(p.work_pixels, Params::auto_work_pixels);
  EXPECT_THROW(set_param(p, "work_pixels", "-5"), Error);
  EXPECT_THROW(set_param(p, "work_pixels", "1000"), Error);  // below 160x120
  set_param(p, "work_pixels", "19200");
  EXPECT_EQ(p.work_pixels, 19200);
}

// The lettered dome as a 1080p kiosk camera sees it: one render serves the tests below.
const synth::Scene& kiosk_dome_1080p() {
  static const synth::Scene s = synth::kiosk_capture(
      synth::make_scene("lettered-dome", cv::Size(1920, 1080)), synth::kiosk_for("lettered-dome"));
  return s;
}

TEST(WorkFrame, TheEdgeIsPlacedOnTheFramesPixels) {
  const synth::Scene& s = kiosk_dome_1080p();
  Params p = resolve_params([] {
    Params q;
    q.mode = "color-sfs";
    return q;
  }());
  const int f = work_factor(s.image.size(), p.work_pixels);
  ASSERT_EQ(f, 3);
  const cv::Mat work = reduce_frame(s.image, f);
  const Outline coarse = backdrop_outline(work, backdrop_from_border(work), p);
  const Outline fine = outline_on_frame(coarse, s.image, f, p);
  ASSERT_EQ(fine.mask.size(), s.image.size());
  ASSERT_EQ(fine.components.size(), 1u);
  // Measured: 0.9956 (the frame's own outline, found at full size: 0.9950).
  EXPECT_GT(iou(fine.mask, s.mask), 0.994);
  // What the depth stages read is the work frame's colour test, block for block.
  cv::Mat blocks;
  cv::resize(pixels_read(coarse), blocks, s.image.size(), 0, 0, cv::INTER_NEAREST);
  EXPECT_EQ(cv::countNonZero(pixels_read(fine) != blocks), 0);
}

// A red disc on grey paper, its edge antialiased, off the work frame's blocks: the blocks'
// staircase lies up to a block off the edge, the placed edge within a pixel.
TEST(WorkFrame, ThePlacedEdgeIsNearerTheTruthThanTheBlocks) {
  constexpr int kSub = 8;  // antialiasing: the disc drawn 8 times larger, then averaged
  cv::Mat big(540 * kSub, 960 * kSub, CV_8UC3, cv::Scalar(170, 175, 180));
  cv::circle(big, {301 * kSub + 3, 200 * kSub + 5}, 21 * kSub, cv::Scalar(40, 50, 200), cv::FILLED);
  cv::Mat truth_big = cv::Mat::zeros(big.size(), CV_8U);
  cv::circle(truth_big, {301 * kSub + 3, 200 * kSub + 5}, 21 * kSub, cv::Scalar(255), cv::FILLED);
  cv::Mat image, truth;
  cv::resize(big, image, {960, 540}, 0, 0, cv::INTER_AREA);
  cv::resize(truth_big, truth, {960, 540}, 0, 0, cv::INTER_AREA);
  truth = truth >= 128;
  Params p;
  p.outline = "backdrop";
  p.max_objects = 0;
  p.min_object_area = 0.001;
  const int f = 3;
  const cv::Mat work = reduce_frame(image, f);
  const Outline coarse = backdrop_outline(work, backdrop_from_border(work), p);
  cv::Mat blocks;
  cv::resize(coarse.mask, blocks, image.size(), 0, 0, cv::INTER_NEAREST);
  const Outline fine = outline_on_frame(coarse, image, f, p);
  ASSERT_EQ(fine.components.size(), 1u);
  // Measured: the blocks 0.931, the placed edge 1.000.
  EXPECT_GT(iou(fine.mask, truth), 0.99);
  EXPECT_GT(iou(fine.mask, truth), iou(blocks, truth) + 0.03);
}

TEST(WorkFrame, A1080pFrameGivesTheModelOfItsWorkFrameInTheFramesPixels) {
  const synth::Scene& s = kiosk_dome_1080p();
  Params p;
  p.mode = "color-sfs";
  const Reconstruction reduced = reconstruct(s.image, p);
  p.work_pixels = 0;
  const Reconstruction full = reconstruct(s.image, p);
  EXPECT_EQ(reduced.work_factor, 3);
  EXPECT_EQ(full.work_factor, 1);
  EXPECT_EQ(reduced.image_size, s.image.size());
  // The interior grid every 30 px instead of 10: about a ninth of the vertices, plus the outline.
  EXPECT_LT(reduced.mesh.points.size(), full.mesh.points.size() / 4);
  for (const auto& q : reduced.pixels) ASSERT_TRUE(cv::Rect({}, s.image.size()).contains(q));
  // Depth is in the frame's pixels either way: a length in work pixels would read a third of
  // the dome's height. Measured: the dome 432 px high, 307 px from the work grid, 249 from the
  // full-size one.
  double truth = 0;
  cv::minMaxLoc(s.depth, nullptr, &truth);
  const auto top = [](const Reconstruction& r) {
    return *std::max_element(r.depth.begin(), r.depth.end());
  };
  EXPECT_GT(top(reduced), 0.6 * truth);
  EXPECT_LT(top(reduced), 1.2 * truth);
  EXPECT_GT(top(full), 0.5 * truth);
}

}  // namespace
}  // namespace shadescan
