// solid = true: the relief closed into a printable solid, checked with CGAL's Polygon Mesh
// Processing the way a slicer would see it: closed, outward, not self-intersecting.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <array>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "io/model.hpp"
#include "pipeline/reconstruct.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"
#include "synth/scene.hpp"

namespace shadescan {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

struct Verdict {
  bool built = false;  // the soup is a polygon mesh (every edge manifold)
  bool closed = false;
  bool outward = false;
  bool self_intersects = true;
  std::size_t components = 0;
};

Verdict judge(const std::vector<Point>& points,
              const std::vector<std::array<std::size_t, 3>>& faces) {
  Verdict v;
  Mesh mesh;
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces)) return v;
  PMP::polygon_soup_to_polygon_mesh(points, faces, mesh);
  v.built = true;
  v.closed = CGAL::is_closed(mesh);
  v.outward = v.closed && PMP::is_outward_oriented(mesh);
  v.self_intersects = PMP::does_self_intersect(mesh);
  auto component = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:c", 0).first;
  v.components = PMP::connected_components(mesh, component);
  return v;
}

Verdict judge(const Model& m) {
  std::vector<Point> points;
  for (auto vh : m.vertices()) {
    const auto p = m.point(vh);
    points.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<std::array<std::size_t, 3>> faces;
  for (auto fh : m.faces()) {
    std::array<std::size_t, 3> f{};
    int k = 0;
    for (auto vh : m.fv_range(fh))
      f[static_cast<std::size_t>(k++)] = static_cast<std::size_t>(vh.idx());
    faces.push_back(f);
  }
  return judge(points, faces);
}

void expect_printable(const Verdict& v, std::size_t components, const std::string& what) {
  EXPECT_TRUE(v.built) << what;
  EXPECT_TRUE(v.closed) << what;
  EXPECT_TRUE(v.outward) << what;
  EXPECT_FALSE(v.self_intersects) << what;
  EXPECT_EQ(v.components, components) << what;
}

Params solid_params(const std::string& mode) {
  Params p;
  p.mode = mode;
  p.solid = true;
  return p;
}

TEST(Solid, TheReliefAloneIsOpen) {
  const synth::Scene s = synth::make_scene("sphere-plate", {320, 240});
  const Reconstruction r = reconstruct(s.image, Params{});
  const Verdict v = judge(build_model(r, Params{}));
  EXPECT_TRUE(v.built);
  EXPECT_FALSE(v.closed);  // what a slicer refuses, and what solid = true is for
}

TEST(Solid, EveryAnalyticSceneClosesIntoAPrintableSolid) {
  for (const auto& name : synth::scene_names()) {
    const synth::Scene s = synth::make_scene(name, {320, 240});
    for (const std::string mode : {"paper", "color-sfs"}) {
      const Params p = solid_params(mode);
      const Reconstruction r = reconstruct(s.image, p);
      const Model m = build_model(r, p);
      expect_printable(judge(m), r.outline.components.size(), name + " / " + mode);
      // Every vertex has its copy on the back, base_depth below the lowest vertex.
      ASSERT_EQ(m.n_vertices(), 2 * r.mesh.points.size()) << name;
      const double lowest = *std::min_element(r.depth.begin(), r.depth.end());
      for (std::size_t i = r.mesh.points.size(); i < m.n_vertices(); ++i)
        EXPECT_FLOAT_EQ(m.point(Model::VertexHandle(static_cast<int>(i)))[2],
                        static_cast<float>(lowest - p.base_depth));
    }
  }
}

// A washer: the hole's outline gets its own wall, facing into the hole.
TEST(Solid, AHoleGetsAWallOfItsOwn) {
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(235, 235, 235));
  cv::circle(image, {160, 120}, 90, cv::Scalar(40, 90, 200), cv::FILLED);
  cv::circle(image, {160, 120}, 35, cv::Scalar(235, 235, 235), cv::FILLED);
  Params p = solid_params("paper");
  p.outline = "backdrop";
  const Reconstruction r = reconstruct(image, p);
  ASSERT_EQ(r.outline.components.size(), 1u);
  const Model m = build_model(r, p);
  expect_printable(judge(m), 1, "washer");
  // Euler characteristic of a closed surface of genus 1: V - E + F = 0.
  EXPECT_EQ(static_cast<long>(m.n_vertices()) - static_cast<long>(m.n_edges()) +
                static_cast<long>(m.n_faces()),
            0);
}

TEST(Solid, TheStlTheCliWritesIsWatertight) {
  test::TempDir dir;
  const auto out = dir / "relief.stl";
  const auto r =
      test::run_shadescan({"reconstruct", test::source_path("samples/vase.png").string(), "-o",
                           out.string(), "--set", "solid=true", "--set", "base_depth=8"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 3>> faces;
  ASSERT_TRUE(CGAL::IO::read_STL(out.string(), points, faces));
  ASSERT_GT(faces.size(), 500u);
  // STL lists each triangle's corners anew: a slicer merges equal points, and so does this.
  PMP::merge_duplicate_points_in_polygon_soup(points, faces);
  expect_printable(judge(points, faces), 1, "vase.stl");
  // Without solid the same file is an open relief.
  const auto open = dir / "open.stl";
  ASSERT_EQ(test::run_shadescan({"reconstruct", test::source_path("samples/vase.png").string(),
                                 "-o", open.string()})
                .exit_code,
            0);
  points.clear();
  faces.clear();
  ASSERT_TRUE(CGAL::IO::read_STL(open.string(), points, faces));
  PMP::merge_duplicate_points_in_polygon_soup(points, faces);
  EXPECT_FALSE(judge(points, faces).closed);
}

TEST(Solid, BadValuesAreUsageErrors) {
  const auto image = test::source_path("samples/vase.png").string();
  test::TempDir dir;
  for (const std::string set : {"solid=yes", "solid=1", "base_depth=0", "base_depth=-2"}) {
    const auto r =
        test::run_shadescan({"reconstruct", image, "-o", (dir / "x.stl").string(), "--set", set});
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_NE(r.err.find(set.substr(0, set.find('='))), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace shadescan
