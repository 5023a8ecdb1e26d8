// A low dome painted in two colours: its outline is not an occluding rim (the cap meets the
// backdrop at a slant, shaded about 0.8 there), and the two paints differ in brightness, so a
// method that takes a dark paint's edge for a rim and the bright one's for a cliff twists it.
#include "synth/scene.hpp"
#include "synth/shapes.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {

Scene two_colour_dome(const SceneOptions& options) {
  const double u = scene_unit(options.size);
  const cv::Point2d centre = frame_centre(options.size);
  const cv::Vec3d teal{0.55, 0.45, 0.10};    // BGR, V = 0.55
  const cv::Vec3d orange{0.15, 0.60, 0.95};  // BGR, V = 0.95

  return render("two-colour-dome", options, [=](cv::Point2d p) -> std::optional<SurfacePoint> {
    auto h = spherical_cap(p, centre, 0.45 * u, 0.2 * u);
    if (!h) return std::nullopt;
    // Split along a diagonal through the centre: each paint has a long stretch of the outline.
    const bool first = (p.x - centre.x) + 0.5 * (p.y - centre.y) < 0;
    return SurfacePoint{*h, first ? teal : orange};
  });
}

}  // namespace shadescan::synth
