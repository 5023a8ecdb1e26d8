#include "io/model.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <utility>
#include <vector>

#include "base/error.hpp"
#include "pipeline/paper/mesh_boundary.hpp"

namespace shadescan {

namespace {

using Face = std::array<int, 3>;

// The corners of every face as the model lists them (see build_model).
std::vector<Face> model_faces(const PlanarMesh& mesh) {
  std::vector<Face> out;
  out.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) out.push_back({f[0], f[2], f[1]});
  return out;
}

Model::VertexHandle add_vertex(Model& m, const Reconstruction& r, std::size_t i, float z) {
  const auto& p = r.mesh.points[i];
  const float w = static_cast<float>(r.image_size.width);
  const float h = static_cast<float>(r.image_size.height);
  const auto v = m.add_vertex(Model::Point(p.x, h - p.y, z));
  const auto& c = r.color[i];  // BGR
  m.set_color(v, Model::Color(c[2], c[1], c[0]));
  m.set_texcoord2D(v, Model::TexCoord2D(p.x / w, 1.0f - p.y / h));
  return v;
}

void add_face(Model& m, Model::VertexHandle a, Model::VertexHandle b, Model::VertexHandle c) {
  // The mesh is manifold by construction (mesh_cgal.cpp splits touching outline vertices); a face
  // OpenMesh refuses would be a hole in a model that claims to be closed.
  if (!m.add_face(a, b, c).is_valid())
    throw Error(ErrorKind::internal, "the model's mesh is not manifold");
}

Model empty_model() {
  Model m;
  m.request_vertex_colors();
  m.request_vertex_texcoords2D();
  m.request_vertex_normals();
  m.request_face_normals();
  return m;
}

}  // namespace

Model build_model(const Reconstruction& r, const Params& params) {
  if (!params.solid) return build_model(r);
  Model m = empty_model();
  const std::size_t n = r.mesh.points.size();
  const std::vector<Face> faces = model_faces(r.mesh);
  const auto walls = open_sides(faces);
  m.reserve(2 * n, 3 * faces.size() + 3 * walls.size(), 2 * faces.size() + 2 * walls.size());
  double lowest = std::numeric_limits<double>::infinity();
  for (double d : r.depth) lowest = std::min(lowest, d);
  const float back = static_cast<float>((n > 0 ? lowest : 0) - params.base_depth);
  std::vector<Model::VertexHandle> top(n), bottom(n);
  for (std::size_t i = 0; i < n; ++i) top[i] = add_vertex(m, r, i, static_cast<float>(r.depth[i]));
  for (std::size_t i = 0; i < n; ++i) bottom[i] = add_vertex(m, r, i, back);
  for (const auto& f : faces) add_face(m, top[f[0]], top[f[1]], top[f[2]]);
  for (const auto& f : faces) add_face(m, bottom[f[0]], bottom[f[2]], bottom[f[1]]);
  // The top runs u -> v along its outline, so the wall runs v -> u there, and u' -> v' along the
  // back, which runs v' -> u': each edge is run both ways, the orientation of a closed surface.
  for (const auto& [u, v] : walls) {
    add_face(m, top[v], top[u], bottom[u]);
    add_face(m, top[v], bottom[u], bottom[v]);
  }
  m.update_normals();
  return m;
}

Model build_model(const Reconstruction& r) {
  Model m = empty_model();
  m.reserve(r.mesh.points.size(), r.mesh.edges.size(), r.mesh.faces.size());
  std::vector<Model::VertexHandle> handle;
  handle.reserve(r.mesh.points.size());
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
    handle.push_back(add_vertex(m, r, i, static_cast<float>(r.depth[i])));
  // The planar mesh is counter-clockwise with y pointing down; flipping y to point up reverses
  // that, so the corners are taken in reverse to face the camera (+z): model_faces.
  for (const auto& f : model_faces(r.mesh)) m.add_face(handle[f[0]], handle[f[1]], handle[f[2]]);
  m.update_normals();
  return m;
}

}  // namespace shadescan
