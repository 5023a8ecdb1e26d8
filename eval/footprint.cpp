#include "eval/footprint.hpp"

#include <opencv2/imgproc.hpp>

namespace shadescan::eval {

cv::Mat footprint(const Reconstruction& r) {
  cv::Mat covered = cv::Mat::zeros(r.image_size, CV_8U);
  for (const auto& f : r.mesh.faces) {
    cv::Point corners[3];
    for (int i = 0; i < 3; ++i) {
      const cv::Point2f& p = r.mesh.points[static_cast<std::size_t>(f[i])];
      corners[i] = cv::Point(cvRound(p.x), cvRound(p.y));
    }
    cv::fillConvexPoly(covered, corners, 3, cv::Scalar(255));
  }
  return covered;
}

double footprint_iou(const Reconstruction& r, const cv::Mat& truth_mask) {
  CV_Assert(truth_mask.type() == CV_8U && truth_mask.size() == r.image_size);
  const cv::Mat model = footprint(r);
  const double both = cv::countNonZero(model & truth_mask);
  const double either = cv::countNonZero(model | truth_mask);
  return either == 0 ? 1.0 : both / either;
}

cv::Mat footprint_picture(const Reconstruction& r, const cv::Mat& truth_mask) {
  CV_Assert(truth_mask.type() == CV_8U && truth_mask.size() == r.image_size);
  const cv::Mat model = footprint(r);
  cv::Mat out(r.image_size, CV_8UC3, cv::Scalar(255, 255, 255));
  out.setTo(cv::Scalar(160, 160, 160), model & truth_mask);
  out.setTo(cv::Scalar(0, 0, 230), model & ~truth_mask);
  out.setTo(cv::Scalar(230, 0, 0), ~model & truth_mask);
  return out;
}

}  // namespace shadescan::eval
