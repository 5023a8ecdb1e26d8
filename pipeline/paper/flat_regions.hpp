#pragma once
// Stage 5, flat-region search (Section IV-D-1).

#include <vector>

#include "pipeline/paper/mesh.hpp"

namespace shadescan {

// A plateau is a connected set of vertices joined by the edges of flat triangles (all three
// vertices at the same level). Each plateau's depth becomes the mean level of the differing
// neighbours around it, counted once per mesh edge that leaves the plateau (the paper's steps
// 1-3). Vertices in no flat triangle, and plateaus with no differing neighbour, keep their level.
// fringe > 0 (not in the paper, Params::plateau_fringe): before steps 1-3, every vertex next to a
// plateau of at least kFringePlateau vertices, itself on no such plateau, whose level is within
// `fringe` of that plateau's mean level joins it (one pass).
std::vector<double> flat_regions(const PlanarMesh& mesh, const std::vector<double>& level,
                                 double fringe = 0);

// A plateau this small (about 30 x 30 px at the paper's grid) may be a clump of noise itself:
// it neither takes in a fringe nor loses its vertices to one.
inline constexpr int kFringePlateau = 10;

}  // namespace shadescan
