#pragma once
// Which vertices of a planar mesh lie on its outline (or a hole's).

#include <vector>

#include "pipeline/paper/mesh.hpp"

namespace shadescan {

// 1 for every vertex of an edge that only one face uses, 0 for the others.
std::vector<char> boundary_vertices(const PlanarMesh& mesh);

}  // namespace shadescan
