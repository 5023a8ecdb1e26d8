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

}  // namespace shadescan
