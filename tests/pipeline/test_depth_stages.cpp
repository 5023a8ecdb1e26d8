// The depth stages on fixtures small enough to work out by hand.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "pipeline/paper/cutting.hpp"
#include "pipeline/paper/flat_regions.hpp"
#include "pipeline/paper/median_smooth.hpp"

namespace shadescan {
namespace {

// A strip of six vertices A..F joined in a chain, as in Fig. 14 (only the edges matter to Eq. 2).
TEST(Cutting, Figure14CountsOnlyTheCrossClusterPairs) {
  //                  A   B   C   D   E   F
  const std::vector<double> depth{10, 20, 70, 60, 30, 40};
  const std::vector<int> label{0, 0, 1, 1, 0, 0};
  const std::vector<std::pair<int, int>> edges{{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}};
  // B-C: |20 - 70| = 50, D-E: |60 - 30| = 30; A-B, C-D, E-F do not count.
  EXPECT_DOUBLE_EQ(cutting_delta(edges, depth, label, 1), 40.0);
  auto lowered = depth;
  lower_cluster(lowered, label, 1, 40.0);
  EXPECT_EQ(lowered, (std::vector<double>{10, 20, 30, 20, 30, 40}));
}

TEST(Cutting, NoCrossEdgeMeansNoDelta) {
  EXPECT_DOUBLE_EQ(cutting_delta({{0, 1}}, {5, 9}, {2, 2}, 2), 0.0);
}

TEST(Cutting, ClustersAreRankedByIntensity) {
  // Three patches: dark blue, red, yellow. Under HSV V red and yellow tie, under grey yellow wins.
  cv::Mat image(60, 90, CV_8UC3);
  image(cv::Rect(0, 0, 30, 60)).setTo(cv::Scalar(90, 0, 0));
  image(cv::Rect(30, 0, 30, 60)).setTo(cv::Scalar(0, 0, 200));
  image(cv::Rect(60, 0, 30, 60)).setTo(cv::Scalar(0, 230, 230));
  const cv::Mat mask(image.size(), CV_8U, cv::Scalar(255));
  const std::vector<cv::Vec3b> vertices{{90, 0, 0}, {0, 0, 200}, {0, 230, 230}, {0, 225, 235}};
  Params p;
  const Clusters c = cluster_colors(image, mask, vertices, p, IntensityKind::gray);
  ASSERT_EQ(c.sizes.size(), 3u);
  EXPECT_EQ(c.label, (std::vector<int>{0, 1, 2, 2}));
  EXPECT_NEAR(c.sizes[0], c.sizes[2], c.sizes[0] * 0.1);
  EXPECT_LT(c.mean_intensity[0], c.mean_intensity[1]);
  EXPECT_LT(c.mean_intensity[1], c.mean_intensity[2]);
  EXPECT_NEAR(c.mean_intensity[2], 100 * (0.587 * 230 + 0.299 * 230) / 255, 0.5);
  // The same input gives the same clustering.
  const Clusters again = cluster_colors(image, mask, vertices, p, IntensityKind::gray);
  EXPECT_EQ(again.label, c.label);
  EXPECT_EQ(again.sizes, c.sizes);
}

// Two flat triangles (0,1,2) and (1,3,2) at level 50 form one plateau; vertices 4 and 5 around
// it are at 30 and 60; vertex 6 is only on a non-flat triangle.
TEST(FlatRegions, PlateauTakesTheMeanOfItsDifferingNeighbours) {
  PlanarMesh m;
  m.points.resize(7);
  m.faces = {{0, 1, 2}, {1, 3, 2}, {0, 2, 4}, {1, 5, 3}, {4, 2, 6}};
  m.edges = {{0, 1}, {0, 2}, {1, 2}, {1, 3}, {2, 3}, {0, 4},
             {2, 4}, {1, 5}, {3, 5}, {2, 6}, {4, 6}};
  const std::vector<double> level{50, 50, 50, 50, 30, 60, 80};
  const auto depth = flat_regions(m, level);
  // Edges leaving the plateau: 0-4 (30), 2-4 (30), 1-5 (60), 3-5 (60), 2-6 (80).
  const double plateau = (30 + 30 + 60 + 60 + 80) / 5.0;
  for (int v : {0, 1, 2, 3}) EXPECT_DOUBLE_EQ(depth[v], plateau) << v;
  EXPECT_DOUBLE_EQ(depth[4], 30);
  EXPECT_DOUBLE_EQ(depth[5], 60);
  EXPECT_DOUBLE_EQ(depth[6], 80);
}

TEST(FlatRegions, EqualLevelsWithoutAFlatTriangleAreNoPlateau) {
  PlanarMesh m;
  m.points.resize(3);
  m.faces = {{0, 1, 2}};
  m.edges = {{0, 1}, {0, 2}, {1, 2}};
  EXPECT_EQ(flat_regions(m, {40, 40, 90}), (std::vector<double>{40, 40, 90}));
  // A mesh that is all one plateau has no differing neighbour and keeps its level.
  EXPECT_EQ(flat_regions(m, {40, 40, 40}), (std::vector<double>{40, 40, 40}));
}

TEST(MedianSmooth, TakesTheMedianWithinTheRadius) {
  const std::vector<cv::Point2f> points{{0, 0}, {10, 0}, {20, 0}, {100, 0}, {0, 14}};
  const std::vector<double> depth{1, 9, 4, 50, 7};
  const auto out = median_smooth(points, depth, 15);
  // Point 0 sees 0, 1 and 4 (10 and 14 px away): {1, 9, 7} -> 7.
  EXPECT_DOUBLE_EQ(out[0], 7);
  // Point 1 sees 0, 1, 2 and 4 (sqrt(296) > 15 excludes 4): {1, 9, 4} -> 4.
  EXPECT_DOUBLE_EQ(out[1], 4);
  // Point 2 sees 1 and 2: {9, 4} -> 6.5.
  EXPECT_DOUBLE_EQ(out[2], 6.5);
  EXPECT_DOUBLE_EQ(out[3], 50);
  EXPECT_DOUBLE_EQ(out[4], 4);  // {1, 7} -> 4
  EXPECT_EQ(median_smooth(points, depth, 0), depth);
}

}  // namespace
}  // namespace shadescan
