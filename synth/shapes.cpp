#include "synth/shapes.hpp"

#include <cmath>

namespace shadescan::synth {

std::optional<Height> half_ellipsoid(cv::Point2d p, cv::Point2d centre, double a, double b,
                                     double height) {
  const double u = (p.x - centre.x) / a;
  const double v = (p.y - centre.y) / b;
  const double s2 = 1.0 - u * u - v * v;
  if (s2 <= 0) return std::nullopt;
  const double s = std::sqrt(s2);
  return Height{height * s, -height * u / (a * s), -height * v / (b * s)};
}

std::optional<Height> spherical_cap(cv::Point2d p, cv::Point2d centre, double base_radius,
                                    double height) {
  const double dx = p.x - centre.x;
  const double dy = p.y - centre.y;
  const double rho2 = dx * dx + dy * dy;
  if (rho2 >= base_radius * base_radius) return std::nullopt;
  // Sphere through the base circle and the apex: R = (a^2 + h^2) / (2h), centre below the plane.
  const double radius = (base_radius * base_radius + height * height) / (2.0 * height);
  const double w = std::sqrt(radius * radius - rho2);
  return Height{w - (radius - height), -dx / w, -dy / w};
}

}  // namespace shadescan::synth
