// kmeans_pp against cv::kmeans itself: the same seed must give the same labels and centres, bit
// for bit, or every model of color-sfs and of the paper's cutting would move.
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/core.hpp>
#include <vector>

#include "base/error.hpp"
#include "pipeline/kmeans.hpp"
#include "pipeline/seeded_rng.hpp"

namespace shadescan {
namespace {

struct Case {
  int n, dims, k, iterations;
  double epsilon;
};

// Points in a few blobs of different spreads, some exactly repeated (k-means++ then draws the
// same point twice and a cluster starts empty, the path cv::kmeans refills).
std::vector<float> blobs(int n, int dims, std::uint64_t seed) {
  cv::RNG rng(seed);
  std::vector<float> out(static_cast<std::size_t>(n) * dims);
  for (int i = 0; i < n; ++i) {
    const int blob = rng.uniform(0, 5);
    for (int j = 0; j < dims; ++j) {
      const float centre = 0.1f * static_cast<float>(blob + j);
      const float spread = blob == 4 ? 0.0f : 0.01f * static_cast<float>(blob + 1);
      out[static_cast<std::size_t>(i) * dims + j] =
          centre + spread * static_cast<float>(rng.gaussian(1.0));
    }
  }
  return out;
}

void expect_as_opencv(const std::vector<float>& points, const Case& c, std::uint64_t seed) {
  SCOPED_TRACE(testing::Message() << "n " << c.n << " dims " << c.dims << " k " << c.k << " seed "
                                  << seed);
  const cv::TermCriteria criteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, c.iterations,
                                  c.epsilon);
  cv::Mat labels, centres;
  std::uint64_t opencv_state_after = 0, state_after = 0;
  {
    SeededRng seeded(seed);
    const cv::Mat data(c.n, c.dims, CV_32F, const_cast<float*>(points.data()));
    cv::kmeans(data, c.k, labels, criteria, 1, cv::KMEANS_PP_CENTERS, centres);
    opencv_state_after = cv::theRNG().state;
  }
  KmeansResult ours;
  {
    SeededRng seeded(seed);
    ours = kmeans_pp(points.data(), c.n, c.dims, c.k, c.iterations, c.epsilon, cv::theRNG());
    state_after = cv::theRNG().state;
  }
  // The same draws, no more and no fewer.
  EXPECT_EQ(state_after, opencv_state_after);
  ASSERT_EQ(ours.labels.size(), static_cast<std::size_t>(c.n));
  int differing = 0;
  for (int i = 0; i < c.n; ++i) differing += ours.labels[i] != labels.at<int>(i);
  EXPECT_EQ(differing, 0);
  ASSERT_EQ(ours.centres.size(), static_cast<std::size_t>(c.k) * c.dims);
  for (int i = 0; i < c.k * c.dims; ++i) {
    // Compared as bits: equal floats are not enough to promise equal models downstream.
    const float theirs = centres.ptr<float>()[i];
    EXPECT_EQ(std::memcmp(&ours.centres[i], &theirs, sizeof(float)), 0)
        << "centre value " << i << ": " << ours.centres[i] << " vs " << theirs;
  }
}

TEST(Kmeans, GivesCvKmeansLabelsAndCentresBitForBit) {
  // The paints' clusterings (2-D, 30 iterations, 1e-4) and the cutting stage's (3-D, 10, 1.0),
  // at the sizes they run at and at the edges (k = n, k = 1, fewer than eight points).
  const std::vector<Case> cases = {
      {4096, 2, 8, 30, 1e-4}, {1024, 2, 5, 30, 1e-4}, {4096, 2, 1, 30, 1e-4},
      {7, 2, 7, 30, 1e-4},    {3, 2, 2, 30, 1e-4},    {4096, 3, 3, 10, 1.0},
      {2000, 3, 8, 30, 1e-4}, {9, 3, 3, 10, 1.0},     {500, 2, 16, 100, 0.0},
  };
  for (const Case& c : cases) {
    for (std::uint64_t seed : {1ull, 7ull, 123456789ull}) {
      expect_as_opencv(blobs(c.n, c.dims, seed * 31 + c.k), c, seed);
    }
  }
}

TEST(Kmeans, RefillsAnEmptyClusterAsOpenCvDoes) {
  // Every point the same: every draw of k-means++ is one point, all but one cluster start empty.
  const std::vector<float> same(2 * 50, 0.25f);
  expect_as_opencv(same, {50, 2, 4, 30, 1e-4}, 1);
  // Two values only, more clusters than values.
  std::vector<float> two(3 * 40);
  for (std::size_t i = 0; i < two.size(); ++i) two[i] = (i / 3) % 2 == 0 ? 10.0f : 200.0f;
  expect_as_opencv(two, {40, 3, 5, 10, 1.0}, 3);
}

TEST(Kmeans, BreaksTiesTowardsTheFirstCentreAsOpenCvDoes) {
  // Integer points of a small square, each four times: many points lie as near one centre as
  // another, and such a point goes to the first.
  std::vector<float> grid;
  for (int r = 0; r < 4; ++r) {
    for (int i = 0; i < 16; ++i) {
      grid.push_back(static_cast<float>(i % 4));
      grid.push_back(static_cast<float>(i / 4));
    }
  }
  for (int k = 2; k <= 6; ++k) {
    for (std::uint64_t seed : {1ull, 2ull, 3ull, 4ull})
      expect_as_opencv(grid, {64, 2, k, 30, 1e-4}, seed);
  }
}

TEST(Kmeans, RefusesWhatItCannotCluster) {
  const std::vector<float> points(8, 0.5f);
  cv::RNG rng(1);
  EXPECT_THROW(kmeans_pp(points.data(), 4, 2, 5, 30, 1e-4, rng), Error);
  EXPECT_THROW(kmeans_pp(points.data(), 4, 2, 0, 30, 1e-4, rng), Error);
  EXPECT_THROW(kmeans_pp(points.data(), 2, 4, 1, 30, 1e-4, rng), Error);
}

}  // namespace
}  // namespace shadescan
