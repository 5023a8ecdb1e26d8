#pragma once
// The published 3D model: an OpenMesh triangle mesh with colours, texcoords and normals.

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "pipeline/reconstruct.hpp"

namespace shadescan {

using Model = OpenMesh::TriMesh_ArrayKernelT<>;

// Per vertex: x = column, y = image height - row, z = depth; colour = RGB of the sampled pixel;
// texcoord u = column / width, v = 1 - row / height; vertex and face normals. Faces are
// counter-clockwise seen from +z (the camera).
Model build_model(const Reconstruction& r);

// As above; with params.solid the relief is closed into a watertight solid for 3D printing: every
// vertex has a copy on a flat back params.base_depth below the lowest vertex (z = const, faces
// facing -z), and each outline edge (of the outer outline and of every hole) a wall of two
// triangles down to it. No boundary edge is left, every face faces outwards, and nothing
// intersects (the relief is a height field over the outline, the back lies below it, the walls
// stand on the outline). The copies keep their vertex's colour and texcoord.
Model build_model(const Reconstruction& r, const Params& params);

}  // namespace shadescan
