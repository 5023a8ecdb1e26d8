#include "io/model.hpp"

namespace shadescan {

Model build_model(const Reconstruction& r) {
  Model m;
  m.request_vertex_colors();
  m.request_vertex_texcoords2D();
  m.request_vertex_normals();
  m.request_face_normals();

  m.reserve(r.mesh.points.size(), r.mesh.edges.size(), r.mesh.faces.size());
  const float w = static_cast<float>(r.image_size.width);
  const float h = static_cast<float>(r.image_size.height);
  std::vector<Model::VertexHandle> handle;
  handle.reserve(r.mesh.points.size());
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i) {
    const auto& p = r.mesh.points[i];
    const auto v = m.add_vertex(Model::Point(p.x, h - p.y, static_cast<float>(r.depth[i])));
    const auto& c = r.color[i];  // BGR
    m.set_color(v, Model::Color(c[2], c[1], c[0]));
    m.set_texcoord2D(v, Model::TexCoord2D(p.x / w, 1.0f - p.y / h));
    handle.push_back(v);
  }
  // The planar mesh is counter-clockwise with y pointing down; flipping y to point up reverses
  // that, so the corners are taken in reverse to face the camera (+z).
  for (const auto& f : r.mesh.faces) m.add_face(handle[f[0]], handle[f[2]], handle[f[1]]);
  m.update_normals();
  return m;
}

}  // namespace shadescan
