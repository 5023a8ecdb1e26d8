#pragma once
// The edges of a planar mesh with the faces that use them, and from them its outline (and
// holes): the sides that only one face has.

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "pipeline/paper/mesh.hpp"

namespace shadescan {

// One undirected edge low < high, how many faces have it as a side (1 on the outline, 2 inside;
// more only in a mesh that is not manifold there), and the direction from -> to in which the
// first face listing it runs it.
struct EdgeUse {
  int low = 0;
  int high = 0;
  int from = 0;
  int to = 0;
  int faces = 0;
};

// Every edge of `faces` once, ascending by (low, high). Corners index 0..n_points-1. Linear in
// the faces (a bucket per vertex, each sorted on its own): sorting all 3 F sides at once cost
// 40 % of the mesh stage at 1080p.
std::vector<EdgeUse> edge_uses(const std::vector<std::array<int, 3>>& faces, std::size_t n_points);

// Directed sides u -> v of faces that no other face shares, each once, in the direction its one
// face runs it (corners taken in the order `faces` lists them), ascending by (min, max).
std::vector<std::pair<int, int>> open_sides(const std::vector<std::array<int, 3>>& faces);

// 1 for every vertex of an open side, 0 for the others.
std::vector<char> boundary_vertices(const PlanarMesh& mesh);

}  // namespace shadescan
