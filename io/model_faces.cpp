#include "io/model_faces.hpp"

#include <algorithm>
#include <cstddef>
#include <string>

#include "base/error.hpp"
#include "pipeline/paper/mesh_boundary.hpp"

namespace shadescan {

namespace {

using HalfedgeHandle = Model::HalfedgeHandle;

[[noreturn]] void not_manifold(Model& m, const char* why) {
  m.clean();  // no half-built connectivity left for a writer to trip over
  throw Error(ErrorKind::internal, std::string("the model's mesh is not manifold (") + why + ")");
}

}  // namespace

void add_faces(Model& m, const std::vector<std::array<int, 3>>& faces) {
  const std::size_t nv = m.n_vertices();
  for (const auto& f : faces) {
    for (const int c : f) {
      if (c < 0 || static_cast<std::size_t>(c) >= nv)
        not_manifold(m, "a face names a vertex the model does not have");
    }
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) not_manifold(m, "a face repeats a corner");
  }

  const std::vector<EdgeUse> edges = edge_uses(faces, nv);

  // Edge k is halfedges 2k (low -> high) and 2k + 1 (high -> low), created in (low, high)
  // order; first_edge[v] is the first edge whose lower corner is v.
  std::vector<int> first_edge(nv + 1, 0);
  for (const EdgeUse& e : edges) {
    if (e.faces > 2) not_manifold(m, "an edge of three faces");
    ++first_edge[static_cast<std::size_t>(e.low) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) first_edge[v + 1] += first_edge[v];
  for (const EdgeUse& e : edges)
    m.new_edge(Model::VertexHandle(e.low), Model::VertexHandle(e.high));
  const auto halfedge = [&](int a, int b) {
    const int low = std::min(a, b), high = std::max(a, b);
    int k = first_edge[static_cast<std::size_t>(low)];
    while (edges[static_cast<std::size_t>(k)].high != high) ++k;  // the side is one of them
    return HalfedgeHandle(2 * k + (a > b ? 1 : 0));
  };

  std::vector<int> faces_at(nv, 0);
  for (const auto& f : faces) {
    const Model::FaceHandle fh = m.new_face();
    HalfedgeHandle h[3];
    for (int i = 0; i < 3; ++i) {
      h[i] = halfedge(f[i], f[(i + 1) % 3]);
      if (m.face_handle(h[i]).is_valid()) not_manifold(m, "a side run twice the same way");
      m.set_face_handle(h[i], fh);
      m.set_halfedge_handle(Model::VertexHandle(f[i]), h[i]);
      ++faces_at[static_cast<std::size_t>(f[i])];
    }
    for (int i = 0; i < 3; ++i) m.set_next_halfedge_handle(h[i], h[(i + 1) % 3]);
    m.set_halfedge_handle(fh, h[2]);  // add_face's choice: the face's corners come out as given
  }

  // The boundary: each vertex on it has one outgoing boundary halfedge (a second would be two
  // fans meeting at the vertex), which OpenMesh wants as the vertex's halfedge, and which
  // follows the boundary halfedge coming in.
  std::vector<HalfedgeHandle> out_boundary(nv);
  for (int h = 0; h < static_cast<int>(m.n_halfedges()); ++h) {
    const HalfedgeHandle heh(h);
    if (m.face_handle(heh).is_valid()) continue;
    const auto from = static_cast<std::size_t>(m.from_vertex_handle(heh).idx());
    if (out_boundary[from].is_valid()) not_manifold(m, "two boundary loops through a vertex");
    out_boundary[from] = heh;
    m.set_halfedge_handle(Model::VertexHandle(static_cast<int>(from)), heh);
  }
  for (int h = 0; h < static_cast<int>(m.n_halfedges()); ++h) {
    const HalfedgeHandle heh(h);
    if (m.face_handle(heh).is_valid()) continue;
    m.set_next_halfedge_handle(
        heh, out_boundary[static_cast<std::size_t>(m.to_vertex_handle(heh).idx())]);
  }

  // One fan around each vertex: turning around it from its halfedge meets all its faces.
  for (std::size_t v = 0; v < nv; ++v) {
    const HalfedgeHandle start = m.halfedge_handle(Model::VertexHandle(static_cast<int>(v)));
    if (!start.is_valid()) continue;  // a vertex no face uses, as add_face leaves it
    int met = 0;
    HalfedgeHandle h = start;
    do {
      if (m.face_handle(h).is_valid()) ++met;
      h = m.next_halfedge_handle(m.opposite_halfedge_handle(h));
    } while (h != start && h.is_valid() && met <= faces_at[v]);
    if (met != faces_at[v]) not_manifold(m, "two fans of faces meeting at a vertex");
  }
}

}  // namespace shadescan
