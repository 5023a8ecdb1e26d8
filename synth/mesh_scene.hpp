#pragma once
// Scenes from scanned meshes: a triangle mesh (an animal, a figurine) lying on the backdrop in a
// pose, painted with a few paints, pictured like the analytic scenes (orthographic, light at the
// camera, white backdrop). Unlike the analytic scenes these have self-occlusion: legs in front
// of a body, a head over a neck, where the height jumps inside the outline.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "synth/scene.hpp"

namespace shadescan::synth {

struct TriangleMesh {
  std::vector<cv::Vec3d> points;
  std::vector<std::array<int, 3>> faces;  // indices into points, either winding
};

struct MeshPose {
  double turn_deg = 0;  // about the mesh's vertical (y) axis
  double tilt_deg = 0;  // then about the camera's horizontal axis
};

// The mesh turned by the pose, scaled so that its outline spans 0.8 u (scene_unit) in its longer
// direction, centred; seen from +z (the mesh's y up is the picture's up). Its lowest point rests
// on the backdrop: depth = height above it, in px. `paints` paints (1..6) from a palette of
// figurine colours, each a patch of the surface around one of `paints` points drawn by `seed`.
// Normals are the mesh's, interpolated across each triangle. Throws Error(usage) for an empty
// mesh, a point not finite, a face naming a missing point, paints outside 1..6, or bad options
// (check_options).
Scene mesh_scene(std::string name, const TriangleMesh& mesh, const MeshPose& pose, int paints,
                 std::uint64_t seed, const SceneOptions& options);

}  // namespace shadescan::synth
