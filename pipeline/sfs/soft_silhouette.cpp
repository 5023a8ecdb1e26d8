#include "pipeline/sfs/soft_silhouette.hpp"

#include <opencv2/imgproc.hpp>

namespace shadescan {

cv::Mat soft_silhouette(const cv::Mat& mask) {
  cv::Mat soft;
  mask.convertTo(soft, CV_32F, 1.0 / 255);
  cv::GaussianBlur(soft, soft, {0, 0}, kSoftSilhouetteSigma);
  return soft;
}

}  // namespace shadescan
