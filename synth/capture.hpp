#pragma once
// What a kiosk camera makes of a scene. The clean scenes follow the paper's assumptions (light
// at the camera, white backdrop, no noise); a kiosk has none of them. kiosk_capture re-lights a
// scene's surface (its normals, albedo and height) the way a kiosk frame comes out:
// - a paper backdrop (light grey, pale blue or off-white) with a faint low-frequency texture;
// - a directional lamp up to 25 deg off the lens axis, with an ambient term: the object casts a
//   soft shadow on the backdrop beside it, and shadows its own far side (a height-field ray
//   test); the backdrop darkens towards an object's foot, where the object hides the ambient;
// - a weak specular (Blinn-Phong) highlight on the object, none on the matte paper;
// - light fall-off across the backdrop (the lamp's spot is off the frame's centre) and lens
//   vignetting;
// - sensor noise, then JPEG compression, as a UVC camera's MJPEG stream delivers.
// The ground truth (depth, the object's height above the backdrop; mask; albedo of the object)
// is the clean scene's: the lamp changes the picture, not the shape.

#include <cstdint>
#include <string>
#include <vector>

#include "synth/scene.hpp"

namespace shadescan::synth {

struct KioskCapture {
  cv::Vec3d paper{0.80, 0.80, 0.80};  // BGR reflectance of the backdrop
  double lamp_tilt_deg = 18;          // off the lens axis, 0..25
  double lamp_azimuth_deg = 35;  // where the lamp is, in the image plane (0 = right, 90 = down)
  double ambient = 0.25;         // share of the light that comes from everywhere
  double penumbra_px = 3;        // softness of the cast shadow's edge (Gaussian sigma)
  double contact = 0.6;          // ambient light lost by the backdrop at an object's foot
  double specular = 0.06;        // peak of the highlight, in units of full white
  double shininess = 40;
  double falloff = 0.22;     // brightness lost from the lamp's spot to the farthest corner
  double vignetting = 0.18;  // brightness lost in the corners by the lens
  double texture = 0.02;     // amplitude of the paper's low-frequency texture
  double noise_sigma = 2.0;  // sensor noise, grey levels
  int jpeg_quality = 85;     // 0 = no compression
  std::uint64_t seed = 1;
};

// The paper colours of the kiosk renders, by name: "light-grey", "pale-blue", "off-white".
const std::vector<std::string>& paper_names();
cv::Vec3d paper_colour(const std::string& name);

// The kiosk the benchmark renders `scene_name` under: paper, lamp direction and tilt, fall-off
// and seed vary from scene to scene (each drawn from the name), so that no scene is lit the
// way its neighbour is. Variant 0 is the benchmark's own kiosk; each other variant is another draw
// of everything (paper, lamp, fall-off, noise) for the same scene: captures nothing was tuned on.
KioskCapture kiosk_for(const std::string& scene_name, int variant = 0);

// The parts of a kiosk capture that can be switched off one by one, to see what each costs a
// mode: "tilt" (the lamp at the camera), "ambient" (with "contact", the backdrop's darkening at
// an object's foot), "contact", "specular", "falloff", "vignetting", "texture", "noise", "jpeg".
const std::vector<std::string>& kiosk_part_names();

// k with each named part switched off (its amount 0). Throws Error(usage) naming an unknown part.
KioskCapture without(KioskCapture k, const std::vector<std::string>& parts);

// The scene with every object painted in the kiosk paper's own colour times `share` (0 < share
// <= max_paper_share, each channel at most 1): white, grey or black on paper of its
// chromaticity, which the backdrop outline's colour test cannot tell from a shadow, or above 1 a
// white brighter than the paper. Only the albedo changes; kiosk_capture renders it. Throws
// Error(usage) for a share outside (0, max_paper_share] (check_paper_share).
inline constexpr double max_paper_share = 1.25;
Scene in_paper_colour(const Scene& scene, const KioskCapture& kiosk, double share);
void check_paper_share(double share);

// The unit vector towards the lamp (x right, y down, z towards the camera), as the pipeline
// reports its estimate (Reconstruction::light).
cv::Vec3d lamp_direction(const KioskCapture& k);

// The scene as the kiosk's camera delivers it: image replaced; shading becomes the light
// actually falling on each pixel (0..1, cast shadows included); albedo of the backdrop becomes
// the paper's; depth, mask and normal stay. Throws Error(usage) for a tilt outside 0..25 deg,
// a JPEG quality outside 0..100 or a negative or non-finite amount.
Scene kiosk_capture(const Scene& clean, const KioskCapture& kiosk);

// Which pixels the lamp does not reach: 255 where the height field stands between the point and
// the lamp. `depth` in px above the backdrop (CV_32F).
cv::Mat cast_shadow(const cv::Mat& depth, double tilt_deg, double azimuth_deg);

}  // namespace shadescan::synth
