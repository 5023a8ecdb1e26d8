// cutting = "local": each bright region lowered by its own border step.
#include <gtest/gtest.h>

#include "pipeline/paper/cutting.hpp"
#include "pipeline/params.hpp"

namespace shadescan {
namespace {

// A path of vertices 0-1-2-3-4-5-6: dark, BRIGHT, BRIGHT, dark, BRIGHT, dark, dark.
struct Path {
  std::vector<std::pair<int, int>> edges{{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}};
  std::vector<int> label{0, 1, 1, 0, 1, 0, 0};
  std::vector<double> depth{10, 30, 32, 12, 50, 11, 10};
};

TEST(CuttingLocal, EachRegionGetsItsOwnBorderStep) {
  const Path p;
  const auto delta = cutting_delta_local(p.edges, p.depth, p.label, 1);
  // Region {1, 2}: borders 0-1 (20) and 2-3 (20). Region {4}: borders 3-4 (38), 4-5 (39).
  EXPECT_DOUBLE_EQ(delta[1], 20.0);
  EXPECT_DOUBLE_EQ(delta[2], 20.0);
  EXPECT_DOUBLE_EQ(delta[4], 38.5);
  EXPECT_DOUBLE_EQ(delta[0], 0.0);
  EXPECT_DOUBLE_EQ(delta[3], 0.0);
  // The paper's global delta is the mean over all four border edges.
  EXPECT_DOUBLE_EQ(cutting_delta(p.edges, p.depth, p.label, 1), (20 + 20 + 38 + 39) / 4.0);
}

TEST(CuttingLocal, ARegionWithNoBorderStaysPut) {
  const std::vector<std::pair<int, int>> edges{{0, 1}, {1, 2}};
  const auto delta = cutting_delta_local(edges, {5, 6, 7}, {1, 1, 1}, 1);
  EXPECT_EQ(delta, (std::vector<double>{0, 0, 0}));
}

TEST(CuttingLocal, IsAParameterChoice) {
  Params p;
  set_param(p, "cutting", "local");
  EXPECT_EQ(p.cutting, "local");
  EXPECT_ANY_THROW(set_param(p, "cutting", "regional"));
}

}  // namespace
}  // namespace shadescan
