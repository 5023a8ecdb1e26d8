// The paper's Fig. 2: points on the plate and on the cap's apex share a normal, hence a
// brightness, although their depths differ; that is the ambiguity the cutting step addresses.
#include <cmath>

#include "synth/scene.hpp"
#include "synth/shapes.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {

Scene sphere_plate(const SceneOptions& options) {
  const double u = scene_unit(options.size);
  const cv::Point2d centre = frame_centre(options.size);
  const double half_side = 0.375 * u;
  const double plate_height = 0.1 * u;
  const double cap_radius = 0.25 * u;
  const double cap_height = 0.2 * u;
  // One material, so that brightness differences are shading alone. Its grey (~124) is far
  // below the white backdrop's, so the plate's fully lit edge still has contrast.
  const cv::Vec3d steel_blue{0.80, 0.55, 0.25};

  return render("sphere-plate", options, [=](cv::Point2d p) -> std::optional<SurfacePoint> {
    if (std::abs(p.x - centre.x) >= half_side || std::abs(p.y - centre.y) >= half_side) {
      return std::nullopt;
    }
    Height h{plate_height, 0, 0};  // the box top faces the camera: normal (0, 0, 1)
    if (auto cap = spherical_cap(p, centre, cap_radius, cap_height)) h = h + *cap;
    return SurfacePoint{h, steel_blue};
  });
}

}  // namespace shadescan::synth
