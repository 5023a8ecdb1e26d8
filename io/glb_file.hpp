#pragma once
// The model as binary glTF 2.0 (.glb), for web viewers and 3D tools.
//
// One mesh of one triangle primitive: POSITION (with its min and max), NORMAL, COLOR_0,
// TEXCOORD_0 and 32-bit indices, in one buffer; one node, one scene; a material that shows the
// vertex colours (white base colour, not metallic, fully rough, double-sided: the model is an
// open relief, and its back would otherwise vanish).
//
// glTF is +Y up, right-handed, in metres, with the front of an asset facing +Z. The model's own
// axes are already those (x = column to the right, y = image height - row up, z = depth towards
// the camera), so the mapping is a shift and a scale, no turn:
//   X = (x - cx) * 0.001,  Y = (y - cy) * 0.001,  Z = z * 0.001
// with (cx, cy) the middle of the model's x and y extent: one pixel (and one depth unit) is a
// millimetre, the model stands upright about the origin and faces a viewer looking down -Z;
// depth 0, the backdrop's plane, is Z = 0. A single picture has no metric scale: the millimetre
// only gives a 640x480 frame the size of a real object (0.64 m across).
// Normals are the model's, of unit length (a degenerate vertex gets +Z). COLOR_0 is the pixel
// colour as glTF defines vertex colours, linear floats: the sRGB bytes decoded (IEC 61966-2-1),
// so that a viewer shows the colours of the picture. TEXCOORD_0 is the image-plane position with
// glTF's origin at the top left: (u, 1 - v) = (column / width, row / height).

#include <string>

#include "io/model.hpp"

namespace shadescan {

inline constexpr float glb_metres_per_unit = 0.001f;

// The .glb file's bytes, the mesh named `name`. The model must have faces and finite points:
// Error(bad_input) otherwise; Error(io) when tinygltf fails to serialise it.
std::string glb_bytes(const Model& model, const std::string& name);

}  // namespace shadescan
