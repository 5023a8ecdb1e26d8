// The scanned shapes of the benchmark, from Debian's libcgal-demo (installed by
// scripts/install-deps): every scene builds, shows its object large enough and painted, and the
// tuning and held-out halves are apart.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <set>

#include "eval/runner.hpp"
#include "eval/scanned.hpp"

namespace shadescan::eval {
namespace {

TEST(Scanned, EightMeshesInThreePosesHalfOfThemHeldOut) {
  std::set<std::string> meshes, held_out;
  for (const auto& s : scanned_scenes()) {
    meshes.insert(s.mesh);
    if (s.held_out) held_out.insert(s.mesh);
    EXPECT_GE(s.paints, 2);
    EXPECT_LE(s.paints, 4);
  }
  EXPECT_EQ(meshes.size(), 8u);
  EXPECT_EQ(held_out.size(), 4u);
  EXPECT_EQ(scanned_scenes().size(), 24u);
  EXPECT_NE(find_scanned("armadillo-1"), nullptr);
  EXPECT_EQ(find_scanned("armadillo-3"), nullptr);
}

TEST(Scanned, EverySceneIsAPaintedObjectOfAFairSize) {
  ASSERT_TRUE(mesh_directory()) << "libcgal-demo is not installed (scripts/install-deps)";
  for (const auto& s : scanned_scenes()) {
    const synth::Scene scene = make_scanned_scene(s, {});
    const double area = cv::countNonZero(scene.mask) / double(scene.mask.total());
    EXPECT_GT(area, 0.05) << s.name;
    EXPECT_LT(area, 0.9) << s.name;
    double top = 0;
    cv::minMaxLoc(scene.depth, nullptr, &top);
    EXPECT_GT(top, 20) << s.name;  // a solid, not a cut-out
    std::set<std::array<int, 3>> paints;
    for (int row = 0; row < scene.albedo.rows; row += 3)
      for (int col = 0; col < scene.albedo.cols; col += 3) {
        if (!scene.mask.at<unsigned char>(row, col)) continue;
        const cv::Vec3f a = scene.albedo.at<cv::Vec3f>(row, col);
        paints.insert({int(a[0] * 100), int(a[1] * 100), int(a[2] * 100)});
      }
    EXPECT_GE(paints.size(), 2u) << s.name;
  }
}

TEST(Scanned, TheBenchmarkRunsThemAndTheyAreInItsDefaultScenes) {
  ASSERT_TRUE(mesh_directory());
  const auto scenes = default_scenes();
  EXPECT_NE(std::find(scenes.begin(), scenes.end(), "elk-2"), scenes.end());
  EvalOptions options;
  options.scenes = {"cow-0"};
  options.modes = {"value"};
  options.captures = {"clean", "kiosk"};
  const auto rows = run_eval(options);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[0].error.empty()) << rows[0].error;
  EXPECT_GT(rows[0].iou, 0.9);
  EXPECT_LT(rows[0].agreement.nrmse, 0.5);
}

}  // namespace
}  // namespace shadescan::eval
