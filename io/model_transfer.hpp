#pragma once
// The mesh a model reader child (read_model) hands back to its parent: plain arrays of
// positions, attributes and vertex-index triangles. The parent checks the whole of it before it
// builds a single vertex, so nothing a damaged file made of the child's mesh (a face naming a
// vertex that is not there, a count that does not add up) can reach the parent's mesh.

#include <string>
#include <string_view>

#include "io/model.hpp"

namespace shadescan {

// What the file held beside positions and faces; the rest is left out of the transfer.
struct HeldAttributes {
  bool colors = false;
  bool texcoords = false;
  bool normals = false;
};

// The mesh as bytes: its points, the attributes held, and the vertex indices of each triangle
// as the mesh gives them (a face of other than three vertices is left out).
std::string flatten_model(const Model& model, HeldAttributes held);

// The mesh `flatten_model` made, rebuilt with OpenMesh's own add_vertex/add_face; only the
// attributes held are left on it. Throws Error(bad_input) when the bytes are not a whole,
// consistent transfer. A triangle OpenMesh refuses (a repeated vertex, a non-manifold edge) is
// left out, as OpenMesh's own readers leave it out.
Model unflatten_model(std::string_view bytes);

}  // namespace shadescan
