#pragma once
// The empty backdrop as a frame shows it: its colour (chromaticity, which a shadow or the lamp's
// fall-off does not change) and its brightness at every pixel (which they do). Measured from the
// frame's own border, where a kiosk's backdrop shows round the object, or from a reference frame
// of the empty backdrop (`background = PATH`).

#include <opencv2/core.hpp>

namespace shadescan {

struct BackdropModel {
  // Chromaticity (b, g) = (B, G) / (B + G + R): one value for the whole backdrop (from the
  // border), or one per pixel (CV_32FC2, from a reference frame).
  cv::Vec2f chroma{1 / 3.0f, 1 / 3.0f};
  cv::Mat chroma_map;
  cv::Mat brightness;      // CV_32F, mean of B, G, R the backdrop has at each pixel
  float noise = 0;         // spread of the backdrop's brightness about the model, grey levels
  float chroma_noise = 0;  // spread of its chromaticity (texture, noise, JPEG's colour rounding)
};

// From the frame's border band (3 % of the shorter side, at least 4 px): the median chromaticity
// and a quadratic brightness surface (fall-off, vignetting) fitted by least squares, refitted
// without the pixels that disagree (an object or a shadow crossing the border).
// `bgr` is CV_8UC3 and at least 16 x 16.
BackdropModel backdrop_from_border(const cv::Mat& bgr);

// From a reference frame of the empty backdrop (CV_8UC3, the frame's size), blurred against
// noise; `frame` rescales its brightness by the median ratio on the border, as auto exposure
// may have changed since the reference was taken.
BackdropModel backdrop_from_reference(const cv::Mat& reference, const cv::Mat& frame);

}  // namespace shadescan
