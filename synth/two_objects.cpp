// Several objects in one frame: the paper reconstructs only the largest, our max_objects more.
#include "synth/scene.hpp"
#include "synth/shapes.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {

Scene two_objects(const SceneOptions& options) {
  const double u = scene_unit(options.size);
  const cv::Point2d centre = frame_centre(options.size);
  const cv::Point2d left = centre - cv::Point2d(0.27 * u, 0);
  const cv::Point2d right = centre + cv::Point2d(0.27 * u, 0);
  const cv::Vec3d green{0.30, 0.75, 0.25};
  const cv::Vec3d blue{0.85, 0.45, 0.20};

  return render("two-objects", options, [=](cv::Point2d p) -> std::optional<SurfacePoint> {
    if (auto h = half_ellipsoid(p, left, 0.19 * u, 0.19 * u, 0.19 * u)) {
      return SurfacePoint{*h, green};
    }
    if (auto h = half_ellipsoid(p, right, 0.15 * u, 0.3 * u, 0.15 * u)) {
      return SurfacePoint{*h, blue};
    }
    return std::nullopt;
  });
}

}  // namespace shadescan::synth
