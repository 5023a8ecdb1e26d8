#pragma once
// A 4 x 2 quad split into two counter-clockwise triangles (seen from +z), every vertex with its
// own colour, texcoord and a normal, as build_model makes them.

#include <vector>

#include "io/model.hpp"

namespace shadescan::test {

inline Model two_triangles() {
  Model m;
  m.request_vertex_colors();
  m.request_vertex_texcoords2D();
  m.request_vertex_normals();
  m.request_face_normals();
  const Model::Point p[4] = {{0, 0, 1}, {4, 0, 2}, {4, 2, 3}, {0, 2, 4}};
  const Model::Color c[4] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {10, 20, 30}};
  const Model::TexCoord2D t[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<Model::VertexHandle> v;
  for (int i = 0; i < 4; ++i) {
    v.push_back(m.add_vertex(p[i]));
    m.set_color(v.back(), c[i]);
    m.set_texcoord2D(v.back(), t[i]);
  }
  m.add_face(v[0], v[1], v[2]);
  m.add_face(v[0], v[2], v[3]);
  m.update_normals();
  return m;
}

}  // namespace shadescan::test
