#pragma once
// The outline (and holes) of a planar mesh: the sides that only one face has.

#include <array>
#include <utility>
#include <vector>

#include "pipeline/paper/mesh.hpp"

namespace shadescan {

// Directed sides u -> v of faces that no other face shares, each once, in the direction its one
// face runs it (corners taken in the order `faces` lists them).
std::vector<std::pair<int, int>> open_sides(const std::vector<std::array<int, 3>>& faces);

// 1 for every vertex of an open side, 0 for the others.
std::vector<char> boundary_vertices(const PlanarMesh& mesh);

}  // namespace shadescan
