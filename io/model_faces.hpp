#pragma once
// The faces of a model, added all at once.

#include <array>
#include <vector>

#include "io/model.hpp"

namespace shadescan {

// Adds the triangles (corners index the vertices already in `m`, 0..n_vertices-1) with their
// whole connectivity in one pass through OpenMesh's kernel: edges, next links, the boundary
// loops and each vertex's outgoing halfedge (a boundary one where there is one), as add_face
// leaves them. add_face instead checks each face against the mesh built so far, which was 60 %
// of a model's build at 1080p. The faces must name vertices of `m` and form a manifold: every
// directed side once, at most two faces an edge, one fan of faces around each vertex. Anything
// else is Error(internal) ("not manifold", as add_face's refusal was), and `m` is left empty.
void add_faces(Model& m, const std::vector<std::array<int, 3>>& faces);

}  // namespace shadescan
