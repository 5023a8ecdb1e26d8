#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "pipeline/paper/mesh.hpp"
#include "pipeline/paper/outline.hpp"
#include "pipeline/paper/vertices.hpp"

namespace shadescan {
namespace {

PlanarMesh mesh_of(const cv::Mat& mask, Params p = {}) {
  return triangulate(generate_vertices(outline_from_mask(mask, p), p));
}

double signed_area(const PlanarMesh& m, const std::array<int, 3>& f) {
  const auto a = m.points[f[0]], b = m.points[f[1]], c = m.points[f[2]];
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
}

// The properties every mesh of the pipeline must have, whatever the shape.
void expect_sound(const PlanarMesh& m, const cv::Mat& mask) {
  ASSERT_FALSE(m.faces.empty());
  std::vector<int> uses(m.points.size(), 0);
  std::map<std::pair<int, int>, int> directed;
  double area = 0;
  for (const auto& f : m.faces) {
    for (int v : f) ++uses[v];
    const double a = signed_area(m, f);
    EXPECT_GT(a, 0) << "face not counter-clockwise (or degenerate)";
    area += a;
    const cv::Point2f c = (m.points[f[0]] + m.points[f[1]] + m.points[f[2]]) / 3.0f;
    EXPECT_NE(mask.at<unsigned char>(cvRound(c.y), cvRound(c.x)), 0)
        << "face outside the shape at " << c;
    for (int i = 0; i < 3; ++i) ++directed[{f[i], f[(i + 1) % 3]}];
  }
  for (std::size_t v = 0; v < uses.size(); ++v) EXPECT_GT(uses[v], 0) << "unused vertex " << v;
  // Consistent orientation and at most two faces an edge: every directed edge occurs once.
  for (const auto& [e, n] : directed) EXPECT_EQ(n, 1) << e.first << "-" << e.second;
  // Faces cover the shape: within the Douglas-Peucker tolerance along the outline.
  const double mask_area = cv::countNonZero(mask);
  EXPECT_NEAR(area, mask_area, 0.06 * mask_area);
  // Manifold vertices: the faces around each vertex form a single fan.
  std::vector<std::set<int>> ring(m.points.size());
  std::vector<int> boundary_out(m.points.size(), 0);
  for (const auto& [e, n] : directed) {
    if (!directed.count({e.second, e.first})) ++boundary_out[e.first];
  }
  for (std::size_t v = 0; v < boundary_out.size(); ++v) {
    EXPECT_LE(boundary_out[v], 1) << "vertex " << v << " joins two fans";
  }
  std::set<std::pair<int, int>> undirected(m.edges.begin(), m.edges.end());
  EXPECT_EQ(undirected.size(), m.edges.size());
  for (const auto& [e, n] : directed) {
    EXPECT_TRUE(undirected.count({std::min(e.first, e.second), std::max(e.first, e.second)}));
  }
}

cv::Mat blank() { return cv::Mat::zeros(240, 320, CV_8U); }

TEST(Mesh, LShape) {
  cv::Mat mask = blank();
  cv::rectangle(mask, cv::Rect(40, 30, 60, 180), cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(40, 150, 200, 60), cv::Scalar(255), cv::FILLED);
  expect_sound(mesh_of(mask), mask);
}

TEST(Mesh, UShape) {
  cv::Mat mask = blank();
  cv::rectangle(mask, cv::Rect(40, 30, 240, 180), cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(100, 30, 120, 130), cv::Scalar(0), cv::FILLED);
  const PlanarMesh m = mesh_of(mask);
  expect_sound(m, mask);
  // The notch is the concave part a plain Delaunay triangulation would fill.
  for (const auto& f : m.faces) {
    const cv::Point2f c = (m.points[f[0]] + m.points[f[1]] + m.points[f[2]]) / 3.0f;
    EXPECT_FALSE(c.x > 102 && c.x < 218 && c.y < 158) << c;
  }
}

TEST(Mesh, RingHasAHole) {
  cv::Mat mask = blank();
  cv::circle(mask, {160, 120}, 100, cv::Scalar(255), cv::FILLED);
  cv::circle(mask, {160, 120}, 45, cv::Scalar(0), cv::FILLED);
  const PlanarMesh m = mesh_of(mask);
  expect_sound(m, mask);
  for (const auto& f : m.faces) {
    const cv::Point2f c = (m.points[f[0]] + m.points[f[1]] + m.points[f[2]]) / 3.0f;
    EXPECT_GT(cv::norm(c - cv::Point2f(160, 120)), 42) << c;
  }
}

TEST(Mesh, ObjectsTouchingAtACornerStayManifold) {
  // Two squares sharing one corner pixel: one outline that passes that pixel twice.
  cv::Mat mask = blank();
  cv::rectangle(mask, cv::Rect(40, 40, 80, 80), cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(119, 119, 80, 80), cv::Scalar(255), cv::FILLED);
  expect_sound(mesh_of(mask), mask);
}

TEST(Mesh, APinchedVertexIsSplitIntoOnePerFan) {
  // Two squares whose rings share the corner (20, 20): after triangulation that point carries two
  // fans of faces, which a manifold mesh needs as two vertices.
  VertexSet v;
  const std::vector<cv::Point2f> a{{0, 0}, {20, 0}, {20, 20}, {0, 20}};
  const std::vector<cv::Point2f> b{{20, 20}, {40, 20}, {40, 40}, {20, 40}};
  for (const auto* ring : {&a, &b}) {
    const int first = static_cast<int>(v.points.size());
    for (int i = 0; i < 4; ++i) {
      v.points.push_back((*ring)[i]);
      v.segments.emplace_back(first + i, first + (i + 1) % 4);
    }
  }
  v.ring_points = 8;
  const PlanarMesh m = triangulate(v);
  cv::Mat mask = blank();
  cv::rectangle(mask, cv::Rect(0, 0, 20, 20), cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(20, 20, 20, 20), cv::Scalar(255), cv::FILLED);
  expect_sound(m, mask);
  EXPECT_EQ(m.faces.size(), 4u);
  EXPECT_EQ(m.points.size(), 8u) << "7 distinct points, the shared corner twice";
}

TEST(Mesh, GridSpacingAndClearance) {
  cv::Mat mask = blank();
  cv::rectangle(mask, cv::Rect(50, 50, 101, 101), cv::Scalar(255), cv::FILLED);
  Params p;
  const VertexSet v = generate_vertices(outline_from_mask(mask, p), p);
  // Douglas-Peucker reduces the square's outline to its four corners.
  EXPECT_EQ(v.ring_points, 4);
  EXPECT_EQ(v.segments.size(), 4u);
  // Grid multiples of 10 at least 5 px inside [50, 150]: 60, 70, ..., 140 on each axis.
  EXPECT_EQ(v.points.size() - v.ring_points, 9u * 9u);
  for (std::size_t i = v.ring_points; i < v.points.size(); ++i) {
    EXPECT_EQ(static_cast<int>(v.points[i].x) % 10, 0);
    EXPECT_GE(v.points[i].x, 55);
    EXPECT_LE(v.points[i].y, 145);
  }
}

TEST(Mesh, CollinearOrTooFewPointsGiveNoFacesNotACrash) {
  VertexSet line;
  for (int i = 0; i < 4; ++i) line.points.emplace_back(10.0f + i, 20.0f);
  for (int i = 0; i < 4; ++i) line.segments.emplace_back(i, (i + 1) % 4);
  line.ring_points = 4;
  EXPECT_TRUE(triangulate(line).faces.empty());
  VertexSet two;
  two.points = {{1, 1}, {5, 5}};
  two.segments = {{0, 1}, {1, 0}};
  two.ring_points = 2;
  EXPECT_TRUE(triangulate(two).faces.empty());
  EXPECT_TRUE(triangulate(VertexSet{}).faces.empty());
}

}  // namespace
}  // namespace shadescan
