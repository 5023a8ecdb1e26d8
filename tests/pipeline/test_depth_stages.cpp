// The depth stages on fixtures small enough to work out by hand.
#include <gtest/gtest.h>

#include <map>

#include <opencv2/imgproc.hpp>

#include "pipeline/paper/cutting.hpp"
#include "pipeline/paper/flat_regions.hpp"
#include "pipeline/paper/intensity.hpp"
#include "pipeline/paper/median_smooth.hpp"
#include "pipeline/paper/mesh_boundary.hpp"
#include "pipeline/pixel_values.hpp"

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

// A grid of 3 rows x `columns` vertices, each cell split into two triangles; level[column].
PlanarMesh strip(int columns) {
  PlanarMesh m;
  const auto at = [&](int row, int col) { return row * columns + col; };
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < columns; ++col) m.points.emplace_back(col * 10.0f, row * 10.0f);
  for (int row = 0; row + 1 < 3; ++row) {
    for (int col = 0; col + 1 < columns; ++col) {
      m.faces.push_back({at(row, col), at(row + 1, col), at(row, col + 1)});
      m.faces.push_back({at(row, col + 1), at(row + 1, col), at(row + 1, col + 1)});
    }
  }
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < columns; ++col) {
      if (col + 1 < columns) m.edges.emplace_back(at(row, col), at(row, col + 1));
      if (row + 1 < 3) m.edges.emplace_back(at(row, col), at(row + 1, col));
      if (row + 1 < 3 && col + 1 < columns)
        m.edges.emplace_back(at(row, col + 1), at(row + 1, col));
    }
  }
  for (auto& e : m.edges) e = std::minmax(e.first, e.second);
  return m;
}

std::vector<double> levels_by_column(const std::vector<double>& column_level) {
  std::vector<double> level;
  for (int row = 0; row < 3; ++row)
    level.insert(level.end(), column_level.begin(), column_level.end());
  return level;
}

// Columns 0-3 are a plateau of 12 vertices at 50; column 4 (53) is the halo JPEG leaves beside an
// edge; column 5 (20) is the plateau's real border.
TEST(FlatRegions, AFringeJoinsALargePlateauSoOnlyTheRealBorderCounts) {
  const PlanarMesh m = strip(6);
  const auto level = levels_by_column({50, 50, 50, 50, 53, 20});
  // The paper: the fringe is the differing neighbour, and the plateau barely moves.
  const auto paper = flat_regions(m, level, 0);
  EXPECT_DOUBLE_EQ(paper[0], 53);
  EXPECT_DOUBLE_EQ(paper[5], 20);
  // With a fringe of 5 levels, column 4 belongs to the plateau, which takes its border's 20.
  const auto fringed = flat_regions(m, level, 5);
  for (int col = 0; col <= 4; ++col) EXPECT_DOUBLE_EQ(fringed[col], 20) << col;
  EXPECT_DOUBLE_EQ(fringed[5], 20);
  // A neighbour further than the fringe from the plateau's level stays a neighbour.
  EXPECT_EQ(flat_regions(m, levels_by_column({50, 50, 50, 50, 56, 20}), 5),
            flat_regions(m, levels_by_column({50, 50, 50, 50, 56, 20}), 0));
}

TEST(FlatRegions, ASmallPlateauTakesInNoFringe) {
  // Columns 0-2: 9 vertices, one fewer than kFringePlateau.
  static_assert(kFringePlateau == 10);
  const PlanarMesh m = strip(5);
  const auto level = levels_by_column({50, 50, 50, 53, 20});
  EXPECT_EQ(flat_regions(m, level, 5), flat_regions(m, level, 0));
  EXPECT_DOUBLE_EQ(flat_regions(m, level, 5)[0], 53);
}

TEST(MeshBoundary, OnlyTheMiddleRowsInnerVerticesAreInterior) {
  const auto boundary = boundary_vertices(strip(4));
  // Row 1 (vertices 4..7): 5 and 6 are surrounded by faces, 4 and 7 end the row.
  const std::vector<char> expected{1, 1, 1, 1, 1, 0, 0, 1, 1, 1, 1, 1};
  EXPECT_EQ(boundary, expected);
}

// An object of V = 200 (left 12 columns), backdrop of V = 0 masked out, one hot pixel of 255.
TEST(Intensity, APatchMedianIgnoresAHotPixelAndTheBackdrop) {
  cv::Mat image(21, 21, CV_8UC3, cv::Scalar(0, 0, 0));
  image(cv::Rect(0, 0, 12, 21)).setTo(cv::Scalar(200, 50, 50));
  cv::Mat mask(image.size(), CV_8U, cv::Scalar(0));
  mask(cv::Rect(0, 0, 12, 21)).setTo(255);
  image.at<cv::Vec3b>(10, 10) = {255, 255, 255};
  const std::vector<cv::Point> pixels{{10, 10}, {11, 3}};
  const double object = std::round(200 / 255.0 * 100);  // 78
  // Own pixel: the hot pixel reads 100.
  EXPECT_EQ(sample_levels(image, pixels, IntensityKind::value, 100),
            (std::vector<double>{100, object}));
  // The median of the 5 x 5 object pixels: the hot pixel is one of 15; the backdrop, a third of
  // the square at (11, 3), is not read.
  EXPECT_EQ(sample_levels_median(image, mask, pixels, {1, 1}, IntensityKind::value, 100, 2),
            (std::vector<double>{object, object}));
  // Vertices not marked for a patch keep their own pixel; radius 0 is the paper's reading.
  EXPECT_EQ(sample_levels_median(image, mask, pixels, {0, 1}, IntensityKind::value, 100, 2),
            (std::vector<double>{100, object}));
  EXPECT_EQ(sample_levels_median(image, mask, pixels, {1, 1}, IntensityKind::value, 100, 0),
            (std::vector<double>{100, object}));
}

// The patch median against the definition: the (n / 2)-th smallest intensity of the object
// pixels in the square, for both intensities, on noise where every patch differs.
TEST(Intensity, APatchMedianIsTheMiddleOfTheSquaresObjectPixels) {
  cv::Mat image(40, 50, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(256));
  cv::Mat mask(image.size(), CV_8U);
  cv::randu(mask, 0, 2);
  mask *= 255;
  std::vector<cv::Point> pixels;
  for (int y = 0; y < image.rows; y += 3)
    for (int x = 0; x < image.cols; x += 4) pixels.emplace_back(x, y);
  const std::vector<char> patch(pixels.size(), 1);
  for (const auto kind : {IntensityKind::value, IntensityKind::gray}) {
    const auto got = sample_levels_median(image, mask, pixels, patch, kind, 100, 3);
    ASSERT_EQ(got.size(), pixels.size());
    for (std::size_t v = 0; v < pixels.size(); ++v) {
      std::vector<double> values;
      for (int y = pixels[v].y - 3; y <= pixels[v].y + 3; ++y) {
        for (int x = pixels[v].x - 3; x <= pixels[v].x + 3; ++x) {
          if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) continue;
          if (mask.at<unsigned char>(y, x) == 0) continue;
          const auto c = image.at<cv::Vec3b>(y, x);
          values.push_back(kind == IntensityKind::value ? hsv_value(c) : rgb_gray(c));
        }
      }
      ASSERT_FALSE(values.empty());
      std::sort(values.begin(), values.end());
      EXPECT_EQ(got[v], std::round(values[values.size() / 2] * 100)) << "vertex " << v;
    }
  }
}

// Every edge once, ascending, with the faces that have it and the first face's direction; the
// strip's outline is what only one face has. A face repeated (a mesh not manifold there) gives
// its three edges one more face each.
TEST(MeshBoundary, EdgeUsesCountTheFacesOfEveryEdge) {
  PlanarMesh m = strip(4);
  m.faces.push_back(m.faces[2]);
  std::map<std::pair<int, int>, std::pair<int, std::pair<int, int>>> expected;  // faces, first
  for (const auto& f : m.faces) {
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3];
      auto [it, fresh] = expected.try_emplace({std::min(a, b), std::max(a, b)},
                                              std::make_pair(0, std::make_pair(a, b)));
      ++it->second.first;
    }
  }
  const auto uses = edge_uses(m.faces, m.points.size());
  ASSERT_EQ(uses.size(), expected.size());
  auto want = expected.begin();
  int open = 0;
  for (const auto& e : uses) {
    EXPECT_EQ(std::make_pair(e.low, e.high), want->first);
    EXPECT_EQ(e.faces, want->second.first) << e.low << "-" << e.high;
    EXPECT_EQ(std::make_pair(e.from, e.to), want->second.second) << e.low << "-" << e.high;
    open += e.faces == 1;
    ++want;
  }
  // The strip's outline: 2 + 2 sides across the ends, 3 + 3 along the rows; repeating face 2
  // ({1, 5, 2}) gives the top row's side 1-2 a second face.
  EXPECT_EQ(open, 9);
  const auto sides = open_sides(m.faces);
  EXPECT_EQ(sides.size(), 9u);
  // Face {0, 4, 1} runs 0 -> 4 -> 1 -> 0: its side on the top row is open, run 1 -> 0.
  EXPECT_NE(std::find(sides.begin(), sides.end(), std::make_pair(1, 0)), sides.end());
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
