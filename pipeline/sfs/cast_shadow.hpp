#pragma once
// The lamp as the backdrop shows it. A lamp off the lens axis throws the object's shadow on the
// backdrop on the side away from it, and the shadow is lit by the ambient light alone: where it
// lies gives the lamp's azimuth, how dark it is the ambient share. An outline that shows no rim
// (a plate's edge, a box) says neither; the backdrop beside it does.

#include <opencv2/core.hpp>

namespace shadescan {

struct CastShadow {
  int pixels = 0;      // backdrop pixels read as the cast shadow; 0: none seen
  double azimuth = 0;  // radians, towards the lamp in the image plane (x right, y down)
  // Mean of the unit vectors pointing away from the object at the shadow's pixels, 0..1: near 1
  // for a shadow on one side, near 0 for a dark ring all round (no lamp off the axis in it).
  double concentration = 0;
  // The shadow's brightness over the lit backdrop's at the same pixel (the median over its core,
  // a pixel in from its edge): a / (a + (1 - a) cos t) for ambient share a and lamp tilt t.
  double ratio = 1;
};

// bgr: the picture (CV_8UC3); mask: the objects (CV_8U, non-zero = object, its size);
// light_field: the backdrop's brightness at every pixel (BackdropModel::brightness, the mean of
// B, G, R; CV_32F), its size. The
// shadow is the backdrop within about half the object's size of it that reads below
// kShadowRatio of the lit backdrop (the penumbra's middle and darker). None is read without a
// light field, or with fewer than kLeastShadowPixels such pixels.
CastShadow read_cast_shadow(const cv::Mat& bgr, const cv::Mat& mask, const cv::Mat& light_field);

}  // namespace shadescan
