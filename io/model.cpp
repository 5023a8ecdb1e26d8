#include "io/model.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <utility>
#include <vector>

#include "io/model_faces.hpp"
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

void add_vertex(Model& m, const Reconstruction& r, std::size_t i, float z) {
  const auto& p = r.mesh.points[i];
  const float w = static_cast<float>(r.image_size.width);
  const float h = static_cast<float>(r.image_size.height);
  const auto v = m.add_vertex(Model::Point(p.x, h - p.y, z));
  const auto& c = r.color[i];  // BGR
  m.set_color(v, Model::Color(c[2], c[1], c[0]));
  m.set_texcoord2D(v, Model::TexCoord2D(p.x / w, 1.0f - p.y / h));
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
  // Vertex i of the relief is model vertex i, its copy on the back n + i.
  for (std::size_t i = 0; i < n; ++i) add_vertex(m, r, i, static_cast<float>(r.depth[i]));
  for (std::size_t i = 0; i < n; ++i) add_vertex(m, r, i, back);
  const int b = static_cast<int>(n);
  std::vector<Face> solid;
  solid.reserve(2 * faces.size() + 2 * walls.size());
  solid.insert(solid.end(), faces.begin(), faces.end());
  for (const auto& f : faces) solid.push_back({b + f[0], b + f[2], b + f[1]});
  // The top runs u -> v along its outline, so the wall runs v -> u there, and u' -> v' along the
  // back, which runs v' -> u': each edge is run both ways, the orientation of a closed surface.
  for (const auto& [u, v] : walls) {
    solid.push_back({v, u, b + u});
    solid.push_back({v, b + u, b + v});
  }
  // The mesh is manifold by construction (mesh_cgal.cpp splits touching outline vertices); a face
  // that would not be is refused, not left as a hole in a model that claims to be closed.
  add_faces(m, solid);
  m.update_normals();
  return m;
}

Model build_model(const Reconstruction& r) {
  Model m = empty_model();
  m.reserve(r.mesh.points.size(), r.mesh.edges.size(), r.mesh.faces.size());
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
    add_vertex(m, r, i, static_cast<float>(r.depth[i]));
  // The planar mesh is counter-clockwise with y pointing down; flipping y to point up reverses
  // that, so the corners are taken in reverse to face the camera (+z): model_faces.
  add_faces(m, model_faces(r.mesh));
  m.update_normals();
  return m;
}

}  // namespace shadescan
