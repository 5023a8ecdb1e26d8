#pragma once
// The classic baseline: Tsai & Shah (1994), "Shape from shading using linear approximation".
// The reflectance is linearised in the depth itself: with p = Z(x,y) - Z(x-1,y) and
// q = Z(x,y) - Z(x,y-1), f(Z) = E - R(p, q) = 0 is solved per pixel by the Newton step
// Z^n = Z^(n-1) - f(Z^(n-1)) / f'(Z^(n-1)), Jacobi style over the image, from Z^0 = 0.
// Here R = 1 / sqrt(1 + p^2 + q^2), the light at the camera.

#include <opencv2/core.hpp>

namespace shadescan {

// brightness: CV_32F E in 0..1 (unit albedo); mask: CV_8U, Z stays 0 outside. With the light at
// the camera and Z^0 = 0, f' = (p + q) / (1 + p^2 + q^2)^(3/2) is 0 at the start, where the
// Newton step is undefined: there f' is floored at a small positive value (the surface rises
// above its backdrop) and every step is limited to one depth unit, without which the first step
// of a flat start diverges. Returns CV_32F Z in px.
cv::Mat tsai_shah(const cv::Mat& brightness, const cv::Mat& mask, int iterations);

}  // namespace shadescan
