#pragma once
// Ground-truth scenes: Lambertian pictures of shapes whose depth is known exactly, under the
// paper's assumptions (Sintunata & Aoki 2015, Section III): orthographic camera, light AT the
// camera, so a pixel's brightness is albedo * n.(0,0,1) = albedo / sqrt(1 + |grad z|^2).
//
// Units and conventions, shared by every scene:
// - pixel (col, row) samples the surface at its centre, the point (x, y) = (col, row);
// - depth is in pixels (the same unit as x and y): the height of the surface above the backdrop,
//   0 on the backdrop. The pipeline's depth is in intensity levels; evaluation fits an affine map,
//   so only consistency matters;
// - sizes scale with u = min(3/4 width, height) (480 px at 640x480): scenes are laid out for a
//   4:3 frame and look the same at any size; objects are centred in the frame.
// The backdrop is white: every object's rim is darker than white (its shading falls towards 0
// where the surface turns away, and its flat parts have albedos well below white), so a
// Canny(50, 150) silhouette closes around every object.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace shadescan::synth {

struct Scene {
  std::string name;
  cv::Mat image;    // CV_8UC3, BGR
  cv::Mat depth;    // CV_32F, px above the backdrop, 0 on the backdrop
  cv::Mat mask;     // CV_8U, 255 = object, 0 = backdrop; equals depth > 0
  cv::Mat albedo;   // CV_32FC3, BGR reflectance in 0..1 (the backdrop's is 1, 1, 1)
  cv::Mat shading;  // CV_32F, n.l = 1 / sqrt(1 + |grad z|^2) in 0..1 (1 on the backdrop)
  cv::Mat normal;   // CV_32FC3 unit surface normal (x right, y down, z to the camera)
};

struct SceneOptions {
  cv::Size size{640, 480};
  // Moves the object(s) by this many px (x right, y down), e.g. for replay sequences.
  cv::Point2d offset{0, 0};
  // Standard deviation of Gaussian noise added to the 8-bit image, in grey levels; 0 = none.
  // The depth, mask, albedo and shading stay noise-free.
  double noise_sigma = 0;
  std::uint64_t noise_seed = 1;  // fixed, so one set of options always gives one picture
  // JPEG quality the picture is compressed at after the noise (1..100), as a camera's MJPEG
  // would; 0 = none.
  int jpeg_quality = 0;
};

// Sizes the scenes accept: each side in [min_side, max_side].
inline constexpr int min_side = 32;
inline constexpr int max_side = 4096;  // ~400 MB of maps at the top

// The paper's Fig. 2: a raised square plate facing the camera (a box top, fully lit) carrying a
// spherical cap of the same material. The plate and the cap's apex have equal brightness; the
// cap's rim, where its surface meets the plate at a slant, is darker.
// Plate: side 0.75 u, height 0.1 u. Cap: base radius 0.25 u, height 0.2 u, centred.
Scene sphere_plate(const SceneOptions& options = {});

// The paper's Fig. 4: a red half-ellipsoid dome (semi-axes 0.55 u x 0.4 u, height 0.4 u) with
// "SHADE" painted on it in yellow. Red and yellow have the same HSV V (equal maximum channel) but
// yellow is much brighter in RGB grey: the paper's Fig. 11 argument.
Scene lettered_dome(const SceneOptions& options = {});

// The classic SFS vase (Zhang, Tsai, Cryer & Shah 1999): z = sqrt(f(y)^2 - x^2) with
// f(y) = 0.15 - 0.1 y (6y + 1)^2 (y - 1)^2 (3y - 2)^2, y in [0, 1] down the rows and x across the
// columns: y = (row - top) / L and x = (col - cx) / S with L = 0.9 u, S = 2 L (widened so that
// the neck stays several px wide), top = (height - 1) / 2 - L / 2, cx = (width - 1) / 2;
// depth = S sqrt(f(y)^2 - x^2) px, so each row's cross-section is a half circle in px.
Scene vase(const SceneOptions& options = {});

// A dome (semi-axes 0.5 u x 0.38 u, height 0.35 u) painted with six albedo patches of different
// colours and brightness on an orange base: materials that are not light levels.
Scene patches(const SceneOptions& options = {});

// A dome (semi-axes 0.5 u x 0.38 u, height 0.35 u) with a diagonal groove and a round dent carved
// into it: concave parts, which shading alone cannot tell from convex ones.
Scene concave(const SceneOptions& options = {});

// Two separate objects on one backdrop: a green hemisphere (radius 0.19 u) on the left and a
// blue half-ellipsoid (semi-axes 0.15 u x 0.3 u, height 0.15 u) on the right.
Scene two_objects(const SceneOptions& options = {});

// A spherical cap (base radius 0.45 u, height 0.2 u: it meets the backdrop at a slant, not at a
// rim) painted teal (V 0.55) on one side of a diagonal and orange (V 0.95) on the other.
Scene two_colour_dome(const SceneOptions& options = {});

// Names accepted by make_scene, in a stable order:
// "sphere-plate", "lettered-dome", "vase", "patches", "concave", "two-objects",
// "two-colour-dome".
const std::vector<std::string>& scene_names();

// Renders the scene of that name. Every scene function throws Error(usage) for an unknown name, a
// size outside [min_side, max_side], a negative or non-finite noise or a non-finite offset.
Scene make_scene(std::string_view name, const SceneOptions& options);
Scene make_scene(std::string_view name, cv::Size size = {640, 480});

}  // namespace shadescan::synth
