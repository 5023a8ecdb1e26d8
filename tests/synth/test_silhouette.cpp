// Every scene's outline is found by the paper's contour step (Section IV-A): Canny(50, 150), one
// 3x3 dilation, external contours. The white backdrop must give a closed outline everywhere, even
// where an object darkens to black at its rim.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "synth/scene.hpp"

namespace shadescan::synth {
namespace {

struct Silhouette {
  cv::Mat filled;  // CV_8U, 255 inside the external contours
  int objects = 0;
};

Silhouette canny_silhouette(const cv::Mat& bgr, double min_area) {
  cv::Mat grey, edges;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Canny(grey, edges, 50, 150);
  cv::dilate(edges, edges, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(edges, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  Silhouette s;
  s.filled = cv::Mat::zeros(bgr.size(), CV_8U);
  for (size_t i = 0; i < contours.size(); ++i) {
    if (cv::contourArea(contours[i]) < min_area) continue;
    cv::drawContours(s.filled, contours, static_cast<int>(i), cv::Scalar(255), cv::FILLED);
    ++s.objects;
  }
  return s;
}

class EverySceneOutline : public ::testing::TestWithParam<std::string> {};

TEST_P(EverySceneOutline, CannyAndDilationCloseAroundTheMask) {
  // The dilated outline runs up to 2 px outside the object, which costs more IoU the smaller the
  // object: > 0.95 at the paper's 640x480, > 0.9 at half that.
  for (const auto& [size, min_iou] :
       {std::pair{cv::Size(640, 480), 0.95}, std::pair{cv::Size(320, 240), 0.9}}) {
    const Scene s = make_scene(GetParam(), size);
    SCOPED_TRACE(GetParam() + " " + std::to_string(size.width));
    const Silhouette found = canny_silhouette(s.image, 0.01 * size.area());
    const double overlap = cv::countNonZero(found.filled & s.mask);
    const double either = cv::countNonZero(found.filled | s.mask);
    EXPECT_GT(overlap / either, min_iou);
    // Enclosing: all of the mask is inside the found outline ...
    EXPECT_EQ(overlap, cv::countNonZero(s.mask));
    // ... and the outline is nowhere more than 2 px outside it.
    cv::Mat near_mask;
    cv::dilate(s.mask, near_mask, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
    EXPECT_EQ(cv::countNonZero(found.filled & ~near_mask), 0);
    EXPECT_EQ(found.objects, GetParam() == "two-objects" ? 2 : 1);
  }
}

TEST_P(EverySceneOutline, StillClosesWithMildNoise) {
  SceneOptions options;
  options.noise_sigma = 2;
  const Scene s = make_scene(GetParam(), options);
  const Silhouette found = canny_silhouette(s.image, 0.01 * s.image.size().area());
  const double overlap = cv::countNonZero(found.filled & s.mask);
  EXPECT_GT(overlap / cv::countNonZero(found.filled | s.mask), 0.95);
}

INSTANTIATE_TEST_SUITE_P(Synth, EverySceneOutline, ::testing::ValuesIn(scene_names()),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

}  // namespace
}  // namespace shadescan::synth
