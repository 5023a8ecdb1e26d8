#include "pipeline/pixel_values.hpp"

#include <vector>

namespace shadescan {

cv::Mat value_image(const cv::Mat& bgr) {
  std::vector<cv::Mat> ch;
  cv::split(bgr, ch);
  const cv::Mat v = cv::max(cv::max(ch[0], ch[1]), ch[2]);
  cv::Mat out;
  v.convertTo(out, CV_32F, 1.0 / 255);
  return out;
}

}  // namespace shadescan
