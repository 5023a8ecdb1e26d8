// The vase of the SFS literature (Zhang, Tsai, Cryer & Shah 1999, Durou et al. 2008): a surface
// of revolution whose profile f(y) has a narrow neck and a wide belly.
#include <cmath>

#include "synth/scene.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {

namespace {

double profile(double y) {
  const double a = 6 * y + 1, b = y - 1, c = 3 * y - 2;
  return 0.15 - 0.1 * y * a * a * b * b * c * c;
}

// d profile / dy by the product rule (exact, unlike a finite difference).
double profile_slope(double y) {
  const double a = 6 * y + 1, b = y - 1, c = 3 * y - 2;
  const double g_slope =
      a * a * b * b * c * c +
      y * (12 * a * b * b * c * c + 2 * a * a * b * c * c + 6 * a * a * b * b * c);
  return -0.1 * g_slope;
}

}  // namespace

Scene vase(const SceneOptions& options) {
  const double u = scene_unit(options.size);
  const cv::Point2d centre = frame_centre(options.size);
  const double length = 0.9 * u;      // L: y = 0..1 spans this many rows
  const double width = 2.0 * length;  // S: x = 1 spans this many columns
  const double top = centre.y - length / 2;
  const cv::Vec3d terracotta{0.25, 0.45, 0.80};  // BGR; grey ~ 0.53

  return render("vase", options, [=](cv::Point2d p) -> std::optional<SurfacePoint> {
    const double y = (p.y - top) / length;
    if (y < 0 || y > 1) return std::nullopt;
    const double x = (p.x - centre.x) / width;
    const double f = profile(y);
    const double w2 = f * f - x * x;
    if (w2 <= 0) return std::nullopt;
    const double w = std::sqrt(w2);
    // depth = S w(x, y), with x = (col - cx) / S and y = (row - top) / L.
    const Height h{width * w, -x / w, (width / length) * f * profile_slope(y) / w};
    return SurfacePoint{h, terracotta};
  });
}

}  // namespace shadescan::synth
