// The paper's Fig. 4: yellow words on a red body. Yellow and red share their largest channel,
// so HSV V (the paper's intensity) sees one surface while RGB grey sees bright letters.
#include <opencv2/imgproc.hpp>

#include "synth/scene.hpp"
#include "synth/shapes.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {

namespace {

// The word as a mask in the dome's own frame (the frame before the offset moves it), centred on
// the dome and about 1.3 semi-axes wide.
cv::Mat lettering(cv::Size size, cv::Point2d centre, double semi_axis) {
  const std::string word = "SHADE";
  const int font = cv::FONT_HERSHEY_DUPLEX;
  int baseline = 0;
  const cv::Size unit_text = cv::getTextSize(word, font, 1.0, 1, &baseline);
  const double scale = 1.3 * semi_axis / unit_text.width;
  const int thickness = std::max(1, static_cast<int>(std::lround(scale * 2.5)));
  const cv::Size text = cv::getTextSize(word, font, scale, thickness, &baseline);
  const cv::Point origin(static_cast<int>(std::lround(centre.x - text.width / 2.0)),
                         static_cast<int>(std::lround(centre.y + text.height / 2.0)));
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  cv::putText(mask, word, origin, font, scale, cv::Scalar(255), thickness, cv::LINE_8);
  return mask;
}

}  // namespace

Scene lettered_dome(const SceneOptions& options) {
  check_options(options);  // before the lettering allocates a picture of that size
  const double u = scene_unit(options.size);
  const cv::Point2d centre = frame_centre(options.size);
  const double a = 0.55 * u;
  const double b = 0.4 * u;
  const double height = 0.4 * u;
  const cv::Vec3d red{0.10, 0.10, 0.86};     // BGR; V = 0.86, grey ~ 0.31
  const cv::Vec3d yellow{0.10, 0.86, 0.86};  // BGR; V = 0.86, grey ~ 0.77
  const cv::Mat letters = lettering(options.size, centre, a);

  return render("lettered-dome", options, [=](cv::Point2d p) -> std::optional<SurfacePoint> {
    auto h = half_ellipsoid(p, centre, a, b, height);
    if (!h) return std::nullopt;
    const cv::Point pixel(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
    const bool on_letter = pixel.inside(cv::Rect(0, 0, letters.cols, letters.rows)) &&
                           letters.at<unsigned char>(pixel) != 0;
    return SurfacePoint{*h, on_letter ? yellow : red};
  });
}

}  // namespace shadescan::synth
