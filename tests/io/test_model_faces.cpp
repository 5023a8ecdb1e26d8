// add_faces against OpenMesh's own add_face, face by face: the same mesh, the same faces with
// the same corners first, the same boundary, and a refusal of what is not a manifold.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "base/error.hpp"
#include "io/model_faces.hpp"
#include "pipeline/reconstruct.hpp"

namespace shadescan {
namespace {

using Faces = std::vector<std::array<int, 3>>;

Model with_vertices(int n) {
  Model m;
  m.request_vertex_normals();
  m.request_face_normals();
  for (int i = 0; i < n; ++i)
    m.add_vertex(Model::Point(static_cast<float>(i % 7), static_cast<float>(i / 7),
                              static_cast<float>((i * 37) % 11)));
  return m;
}

Model by_add_face(int n, const Faces& faces) {
  Model m = with_vertices(n);
  for (const auto& f : faces) {
    EXPECT_TRUE(
        m.add_face(Model::VertexHandle(f[0]), Model::VertexHandle(f[1]), Model::VertexHandle(f[2]))
            .is_valid());
  }
  m.update_normals();
  return m;
}

Model by_add_faces(int n, const Faces& faces) {
  Model m = with_vertices(n);
  add_faces(m, faces);
  m.update_normals();
  return m;
}

std::vector<int> corners(const Model& m, Model::FaceHandle f) {
  std::vector<int> out;
  for (auto v : m.fv_range(f)) out.push_back(v.idx());
  return out;
}

std::vector<int> faces_around(const Model& m, Model::VertexHandle v) {
  std::vector<int> out;
  for (auto f : m.vf_range(v)) out.push_back(f.idx());
  std::sort(out.begin(), out.end());
  return out;
}

void expect_same_mesh(const Model& want, const Model& got) {
  ASSERT_EQ(got.n_vertices(), want.n_vertices());
  ASSERT_EQ(got.n_edges(), want.n_edges());
  ASSERT_EQ(got.n_faces(), want.n_faces());
  for (auto f : want.faces()) {
    EXPECT_EQ(corners(got, f), corners(want, f)) << "face " << f.idx();
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(got.normal(f)[k], want.normal(f)[k]);
  }
  for (auto v : want.vertices()) {
    EXPECT_EQ(got.is_boundary(v), want.is_boundary(v)) << "vertex " << v.idx();
    EXPECT_EQ(faces_around(got, v), faces_around(want, v)) << "vertex " << v.idx();
    EXPECT_EQ(got.valence(v), want.valence(v)) << "vertex " << v.idx();
    EXPECT_TRUE(got.is_manifold(v));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got.normal(v)[k], want.normal(v)[k], 1e-6);
  }
  // Every halfedge's links agree with each other, and a boundary one goes round its loop.
  for (auto h : got.halfedges()) {
    const auto next = got.next_halfedge_handle(h);
    EXPECT_EQ(got.from_vertex_handle(next), got.to_vertex_handle(h));
    EXPECT_EQ(got.prev_halfedge_handle(next), h);
    EXPECT_EQ(got.face_handle(next), got.face_handle(h));
  }
}

// A 5 x 4 grid of vertices in two triangles a cell, with cell (1, 1) left out: an outline
// and a hole.
Faces grid_with_a_hole() {
  Faces out;
  const auto at = [](int row, int col) { return row * 7 + col; };
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col) {
      if (row == 1 && col == 1) continue;
      out.push_back({at(row, col), at(row + 1, col), at(row, col + 1)});
      out.push_back({at(row, col + 1), at(row + 1, col), at(row + 1, col + 1)});
    }
  }
  return out;
}

TEST(ModelFaces, AGridWithAHoleIsTheMeshAddFaceBuilds) {
  const Faces faces = grid_with_a_hole();
  expect_same_mesh(by_add_face(28, faces), by_add_faces(28, faces));
}

TEST(ModelFaces, AClosedSurfaceHasNoBoundary) {
  // A tetrahedron, every face counter-clockwise seen from outside.
  const Faces faces{{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  const Model m = by_add_faces(4, faces);
  expect_same_mesh(by_add_face(4, faces), m);
  for (auto v : m.vertices()) EXPECT_FALSE(m.is_boundary(v));
}

TEST(ModelFaces, AReconstructionsMeshIsTheMeshAddFaceBuilds) {
  // A real mesh: a disc with a square hole through the pipeline, corners as build_model takes them.
  cv::Mat image(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::circle(image, {80, 60}, 45, cv::Scalar(40, 128, 255), cv::FILLED);
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
  cv::circle(mask, {80, 60}, 45, cv::Scalar(255), cv::FILLED);
  mask(cv::Rect(70, 50, 20, 20)).setTo(0);
  Params p;
  p.mode = "value";
  const Reconstruction r = reconstruct(image, p, mask);
  const int n = static_cast<int>(r.mesh.points.size());
  ASSERT_GT(n, 50);
  Faces faces;
  for (const auto& f : r.mesh.faces) faces.push_back({f[0], f[2], f[1]});
  expect_same_mesh(by_add_face(n, faces), by_add_faces(n, faces));
}

TEST(ModelFaces, WhatIsNotAManifoldIsRefusedAndLeavesNoMesh) {
  const std::vector<Faces> bad{
      {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}},  // edge 0-1 in three faces
      {{0, 1, 2}, {0, 1, 3}},             // side 0 -> 1 run twice
      {{0, 1, 2}, {0, 3, 4}},             // two triangles touching at vertex 0 only
      // Two tetrahedra sharing only vertex 0: closed, no boundary, two fans at 0.
      {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 5, 4}, {0, 4, 6}, {4, 5, 6}, {5, 0, 6}},
      {{0, 1, 1}},  // a corner twice
      {{0, 1, 9}},  // a vertex the model does not have
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    Model m = with_vertices(7);
    try {
      add_faces(m, bad[i]);
      ADD_FAILURE() << "case " << i << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::internal) << "case " << i;
    }
    EXPECT_EQ(m.n_faces(), 0u) << "case " << i;
  }
}

}  // namespace
}  // namespace shadescan
