#pragma once
// What a scene is made of: a function telling, for each point of the image plane, whether an
// object is there and, if so, its height, slope and albedo. render() turns it into a Scene by
// the Lambertian law with the light at the camera.

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "synth/scene.hpp"

namespace shadescan::synth {

// A height z(x, y) in px with its exact partial derivatives. Slopes are analytic rather than
// finite differences of the depth map, because the depth map jumps at a plate's edge and is
// vertical at a dome's rim, where differences of samples would give the wrong shading.
struct Height {
  double z = 0;
  double dz_dx = 0;  // x = column direction
  double dz_dy = 0;  // y = row direction (down)
};

inline Height operator+(Height a, const Height& b) {
  return {a.z + b.z, a.dz_dx + b.dz_dx, a.dz_dy + b.dz_dy};
}

struct SurfacePoint {
  Height height;
  cv::Vec3d albedo;  // BGR reflectance, 0..1
};

// Called at every pixel centre (x, y) = (col, row), already moved back by the scene's offset so
// that scenes describe their geometry around a fixed centre. std::nullopt = backdrop.
using Surface = std::function<std::optional<SurfacePoint>(cv::Point2d)>;

// Throws Error(usage) for a size outside [min_side, max_side], a negative or non-finite noise,
// a JPEG quality outside 0..100 or a non-finite offset.
void check_options(const SceneOptions& options);

// Adds Gaussian noise of `sigma` grey levels to an 8-bit BGR picture (rounded, saturated), the
// same for one seed.
void add_noise(cv::Mat& image, double sigma, std::uint64_t seed);

// Compresses an 8-bit BGR picture to JPEG at `quality` (1..100) and decodes it again.
void compress_jpeg(cv::Mat& image, int quality);

// Noise, then JPEG, as SceneOptions asks: the last step of every scene's picture.
void apply_sensor(cv::Mat& image, const SceneOptions& options);

// Samples the surface at every pixel; a point whose height is not positive counts as backdrop.
// Checks the options first.
Scene render(std::string name, const SceneOptions& options, const Surface& surface);

// The centre of the frame in pixel-centre coordinates, and the unit u = min(3/4 width, height)
// that every scene's dimensions are fractions of.
cv::Point2d frame_centre(cv::Size size);
double scene_unit(cv::Size size);

}  // namespace shadescan::synth
