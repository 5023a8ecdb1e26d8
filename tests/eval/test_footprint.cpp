// The footprint IoU of the benchmark: on a hand-made mesh, and on a real run where the kiosk's
// picture is compared with the clean one.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "eval/footprint.hpp"
#include "eval/runner.hpp"

namespace shadescan::eval {
namespace {

// Two triangles covering the square [10, 29] x [10, 29] of a 64 x 48 frame.
Reconstruction square() {
  Reconstruction r;
  r.image_size = {64, 48};
  r.mesh.points = {{10, 10}, {29, 10}, {29, 29}, {10, 29}};
  r.mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  return r;
}

TEST(Footprint, CoversTheTrianglesAndNothingElse) {
  const cv::Mat f = footprint(square());
  EXPECT_EQ(cv::countNonZero(f), 20 * 20);
  EXPECT_EQ(f.at<unsigned char>(10, 10), 255);
  EXPECT_EQ(f.at<unsigned char>(29, 29), 255);
  EXPECT_EQ(f.at<unsigned char>(30, 30), 0);
}

TEST(Footprint, IouOfAHalfOverlap) {
  cv::Mat truth = cv::Mat::zeros(48, 64, CV_8U);
  truth(cv::Rect(20, 10, 20, 20)).setTo(255);  // shifted right by half the square
  // 200 shared pixels of 600 covered by either.
  EXPECT_NEAR(footprint_iou(square(), truth), 200.0 / 600.0, 1e-12);
  Reconstruction nothing;
  nothing.image_size = {64, 48};
  EXPECT_DOUBLE_EQ(footprint_iou(nothing, cv::Mat::zeros(48, 64, CV_8U)), 1.0);
}

TEST(Footprint, PictureShowsWhereEachSideErrs) {
  cv::Mat truth = cv::Mat::zeros(48, 64, CV_8U);
  truth(cv::Rect(20, 10, 20, 20)).setTo(255);
  const cv::Mat picture = footprint_picture(square(), truth);
  ASSERT_EQ(picture.type(), CV_8UC3);
  auto count = [&](cv::Vec3b colour) {
    int n = 0;
    picture.forEach<cv::Vec3b>([&](const cv::Vec3b& p, const int*) { n += p == colour; });
    return n;
  };
  EXPECT_EQ(count({160, 160, 160}), 200);  // both
  EXPECT_EQ(count({0, 0, 230}), 200);      // red: the model's only (x 10..19)
  EXPECT_EQ(count({230, 0, 0}), 200);      // blue: the truth's only (x 30..39)
  EXPECT_EQ(count({255, 255, 255}), 64 * 48 - 600);
  EXPECT_EQ(picture.at<cv::Vec3b>(15, 12), cv::Vec3b(0, 0, 230));
  EXPECT_EQ(picture.at<cv::Vec3b>(15, 35), cv::Vec3b(230, 0, 0));
}

TEST(EvalCapture, KioskRowsBesideCleanRowsWithTheirIou) {
  EvalOptions options;
  options.scenes = {"sphere-plate"};
  options.modes = {"paper"};
  options.captures = {"clean", "kiosk"};
  const auto rows = run_eval(options);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].capture, "clean");
  EXPECT_EQ(rows[1].capture, "kiosk");
  ASSERT_TRUE(rows[0].error.empty() && rows[1].error.empty()) << rows[1].error;
  EXPECT_GT(rows[0].iou, 0.97);
  EXPECT_GT(rows[1].iou, 0.5);
  EXPECT_LT(rows[0].agreement.nrmse, 0.05);
  // The paper's fix does not hold through the kiosk's camera (issue 9, item 4 to come).
  EXPECT_GT(rows[1].agreement.nrmse, 3 * rows[0].agreement.nrmse);
  options.captures = {"studio"};
  EXPECT_THROW(check_names(options), Error);
}

// Issue 9, part 2: the shaded side of a cream paint next to its cast shadow (the cow's white neck,
// the elephant's legs under a lamp on the other side) was left out as shadow: 0.926 and 0.908 on
// kiosk draw 2 before pipeline/backdrop/shaded_parts, 0.963 and 0.933 with it. The green bowl,
// whose colour JPEG carries onto the paper round it, loses nothing to that tint (0.988; 0.983
// when a part's tint is read from 3 px off the mask instead of 5).
TEST(EvalCapture, TheShadedSideOfACreamPaintIsInTheFootprint) {
  EvalOptions options;
  options.scenes = {"cow-2", "elephant-2"};
  options.modes = {"color-sfs"};
  options.captures = {"kiosk"};
  options.kiosk_variant = 2;
  const auto rows = run_eval(options);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_GT(rows[0].iou, 0.955) << rows[0].scene;
  EXPECT_GT(rows[1].iou, 0.925) << rows[1].scene;
  options.scenes = {"concave"};
  options.kiosk_variant = 0;
  const auto bowl = run_eval(options);
  ASSERT_EQ(bowl.size(), 1u);
  EXPECT_GT(bowl[0].iou, 0.986);
}

}  // namespace
}  // namespace shadescan::eval
