#pragma once
// Stage 5, flat-region search (Section IV-D-1).

#include <vector>

#include "pipeline/paper/mesh.hpp"

namespace shadescan {

// A plateau is a connected set of vertices joined by the edges of flat triangles (all three
// vertices at the same level). Each plateau's depth becomes the mean level of the differing
// neighbours around it, counted once per mesh edge that leaves the plateau (the paper's steps
// 1-3). Vertices in no flat triangle, and plateaus with no differing neighbour, keep their level.
std::vector<double> flat_regions(const PlanarMesh& mesh, const std::vector<double>& level);

}  // namespace shadescan
