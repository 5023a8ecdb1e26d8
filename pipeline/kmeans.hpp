#pragma once
// k-means of a few thousand points of 2 or 3 coordinates (the paints' chromaticities, the cutting
// stage's colours), computing what cv::kmeans computes, bit for bit. cv::kmeans is written for any
// dimension: each point-to-centre distance is a call through OpenCV's HAL and each pass a
// parallel_for_, which for 2-D points is most of its time (the paints' eight clusterings of a
// camera frame took 4-15 ms). With the dimension known the distances are inline and each pass is
// one loop the compiler vectorises.

#include <opencv2/core.hpp>
#include <vector>

namespace shadescan {

struct KmeansResult {
  std::vector<int> labels;     // per point, its cluster
  std::vector<float> centres;  // k x dims, row-major
};

// cv::kmeans(points, k, labels, TermCriteria(EPS | COUNT, max_iterations, epsilon), 1,
// KMEANS_PP_CENTERS, centres) with its random draws taken from `rng` in the same order, so that
// seeding cv::theRNG() and passing it gives the same labels and centres. `points` holds n x dims
// floats, row-major; dims is 2 or 3; 1 <= k <= n. Throws Error(usage) otherwise.
KmeansResult kmeans_pp(const float* points, int n, int dims, int k, int max_iterations,
                       double epsilon, cv::RNG& rng);

// Each of n 2-D points (xs[i], ys[i]) labelled with its nearest of k centres (k x 2 floats), the
// first of equals, the distances summed as kmeans_pp sums them (the paints' labelling of a
// frame, a row at a time).
void nearest_centres(const float* xs, const float* ys, int n, const float* centres, int k,
                     int* labels);

}  // namespace shadescan
