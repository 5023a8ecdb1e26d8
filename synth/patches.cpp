// Several materials on one smooth body: brightness changes at a patch border are albedo, not
// shape, which a method that clusters on colour should see and one that reads V as depth cannot.
#include <array>

#include "synth/scene.hpp"
#include "synth/shapes.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {

namespace {

struct Patch {
  cv::Point2d centre;  // relative to the dome's centre, in u
  double radius;       // in u
  cv::Vec3d albedo;    // BGR
};

// Spread over the dome, including one near the rim; colours differ in hue and in V.
const std::array<Patch, 6> painted_patches{{
    {{-0.25, -0.12}, 0.08, {0.25, 0.70, 0.20}},  // green
    {{0.05, -0.20}, 0.07, {0.85, 0.40, 0.15}},   // blue
    {{0.28, -0.05}, 0.09, {0.20, 0.85, 0.90}},   // yellow
    {{-0.12, 0.14}, 0.08, {0.65, 0.20, 0.55}},   // purple
    {{0.16, 0.18}, 0.07, {0.92, 0.92, 0.92}},    // white
    {{-0.38, 0.05}, 0.06, {0.10, 0.20, 0.35}},   // dark brown
}};

}  // namespace

Scene patches(const SceneOptions& options) {
  const double u = scene_unit(options.size);
  const cv::Point2d centre = frame_centre(options.size);
  const cv::Vec3d orange{0.15, 0.55, 0.95};

  return render("patches", options, [=](cv::Point2d p) -> std::optional<SurfacePoint> {
    auto h = half_ellipsoid(p, centre, 0.5 * u, 0.38 * u, 0.35 * u);
    if (!h) return std::nullopt;
    cv::Vec3d albedo = orange;
    for (const Patch& patch : painted_patches) {
      const cv::Point2d d = p - (centre + patch.centre * u);
      if (d.dot(d) < patch.radius * patch.radius * u * u) albedo = patch.albedo;
    }
    return SurfacePoint{*h, albedo};
  });
}

}  // namespace shadescan::synth
