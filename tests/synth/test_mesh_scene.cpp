// Scenes from triangle meshes, on a cube whose picture is known exactly: a square of 0.8 u
// facing the camera, its depth the cube's side, its normals straight at the camera.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "synth/mesh_scene.hpp"
#include "synth/surface.hpp"

namespace shadescan::synth {
namespace {

// A unit cube wound outward (or inward when `inward`).
TriangleMesh cube(bool inward = false) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.faces.push_back({q[0], q[1], q[2]});
    m.faces.push_back({q[0], q[2], q[3]});
  }
  if (inward)
    for (auto& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

TEST(MeshScene, ACubeFacingTheCameraIsASquareOfItsSide) {
  const SceneOptions options;  // 640 x 480: u = 480, the cube spans 384 px
  const Scene s = mesh_scene("cube", cube(), {}, 1, 7, options);
  const double side = 0.8 * scene_unit(options.size);
  EXPECT_NEAR(cv::countNonZero(s.mask), side * side, 4 * side);
  // Its top is `side` px above the backdrop, lit head-on: shading 1, normal (0, 0, 1).
  const cv::Point centre(320, 240);
  EXPECT_NEAR(s.depth.at<float>(centre), side, 1e-3);
  EXPECT_NEAR(s.shading.at<float>(centre), 1.0, 1e-6);
  EXPECT_NEAR(s.normal.at<cv::Vec3f>(centre)[2], 1.0, 1e-6);
  EXPECT_EQ(s.depth.at<float>(5, 5), 0.0f);
  cv::Mat positive = s.depth > 0;
  EXPECT_EQ(cv::countNonZero(positive != s.mask), 0);  // mask == depth > 0, as every scene
}

TEST(MeshScene, WindingDoesNotChangeThePicture) {
  const Scene out = mesh_scene("cube", cube(false), {30, 20}, 2, 3, {});
  const Scene in = mesh_scene("cube", cube(true), {30, 20}, 2, 3, {});
  EXPECT_EQ(cv::norm(out.image, in.image, cv::NORM_INF), 0);
  // Turned and tilted, three faces show, each shaded by its own slope.
  std::vector<int> levels;
  for (int row = 0; row < out.image.rows; ++row)
    for (int col = 0; col < out.image.cols; ++col)
      if (out.mask.at<unsigned char>(row, col))
        levels.push_back(out.image.at<cv::Vec3b>(row, col)[1]);
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  EXPECT_GE(levels.size(), 3u);
}

TEST(MeshScene, BadMeshesAndPaintsAreUsageErrors) {
  TriangleMesh broken = cube();
  broken.faces.push_back({0, 1, 8});
  EXPECT_THROW(mesh_scene("x", broken, {}, 1, 1, {}), Error);
  EXPECT_THROW(mesh_scene("x", TriangleMesh{}, {}, 1, 1, {}), Error);
  EXPECT_THROW(mesh_scene("x", cube(), {}, 0, 1, {}), Error);
  EXPECT_THROW(mesh_scene("x", cube(), {}, 7, 1, {}), Error);
}

}  // namespace
}  // namespace shadescan::synth
