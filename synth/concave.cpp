// Concave parts: a groove and a dent carved into a dome. Under a light at the camera a dent shades
// like a bump (the concave/convex ambiguity of SFS), so this scene tells whether a mode gets the
// sign of curvature from anything but the silhouette.
#include <cmath>

#include "synth/scene.hpp"
#include "synth/shapes.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {

namespace {

// A Gaussian trough of depth `depth` along the line through `through` at angle `angle` (rad).
Height groove(cv::Point2d p, cv::Point2d through, double angle, double depth, double sigma) {
  const double s = std::sin(angle), c = std::cos(angle);
  const double t = -(p.x - through.x) * s + (p.y - through.y) * c;  // distance across the line
  const double g = depth * std::exp(-t * t / (2 * sigma * sigma));
  const double dg_dt = -g * t / (sigma * sigma);
  return {g, dg_dt * -s, dg_dt * c};
}

// A round Gaussian pit of depth `depth` at `centre`.
Height dent(cv::Point2d p, cv::Point2d centre, double depth, double sigma) {
  const cv::Point2d d = p - centre;
  const double g = depth * std::exp(-d.dot(d) / (2 * sigma * sigma));
  return {g, -g * d.x / (sigma * sigma), -g * d.y / (sigma * sigma)};
}

}  // namespace

Scene concave(const SceneOptions& options) {
  const double u = scene_unit(options.size);
  const cv::Point2d centre = frame_centre(options.size);
  const double a = 0.5 * u, b = 0.38 * u, height = 0.35 * u;
  const cv::Vec3d sage{0.55, 0.75, 0.55};  // BGR; grey ~ 0.67

  return render("concave", options, [=](cv::Point2d p) -> std::optional<SurfacePoint> {
    auto dome = half_ellipsoid(p, centre, a, b, height);
    if (!dome) return std::nullopt;
    const Height carved = groove(p, centre, M_PI / 6, 0.1 * u, 0.04 * u) +
                          dent(p, centre + cv::Point2d(0.2, -0.12) * u, 0.12 * u, 0.06 * u);
    // Carvings fade with w = 1 - r^2 towards the rim. Since sqrt(w) >= w and the carvings are at
    // most 0.22 u deep, below the dome's 0.35 u, the carved height stays positive inside.
    const double ux = (p.x - centre.x) / a, vy = (p.y - centre.y) / b;
    const double w = 1 - ux * ux - vy * vy;
    const double dw_dx = -2 * ux / a, dw_dy = -2 * vy / b;
    const Height h{dome->z - w * carved.z, dome->dz_dx - dw_dx * carved.z - w * carved.dz_dx,
                   dome->dz_dy - dw_dy * carved.z - w * carved.dz_dy};
    return SurfacePoint{h, sage};
  });
}

}  // namespace shadescan::synth
