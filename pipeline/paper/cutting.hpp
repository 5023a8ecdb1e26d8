#pragma once
// Stage 6, the cutting algorithm (Section IV-D-2, Eq. 2).

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "pipeline/paper/intensity.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

struct Clusters {
  std::vector<int> label;              // per vertex, 0 = darkest ... k-1 = brightest
  std::vector<int> sizes;              // object pixels sampled into each cluster
  std::vector<double> mean_intensity;  // mean level of each cluster's sampled pixels
  int brightest() const { return static_cast<int>(sizes.size()) - 1; }
};

// k-means (kmeans_k, kmeans_seed) on the colours of about kmeans_samples object pixels taken on a
// regular grid (all pixels would cost 25-150 ms a frame); clusters are ranked by the mean intensity
// of their samples and every vertex takes the nearest cluster centre of its colour.
Clusters cluster_colors(const cv::Mat& bgr, const cv::Mat& mask,
                        const std::vector<cv::Vec3b>& vertex_colors, const Params& params,
                        IntensityKind kind);

// Eq. (2): the mean |I_i - I_j| over mesh edges joining a vertex of cluster `brightest` to a vertex
// of any other cluster; 0 when there is no such edge.
double cutting_delta(const std::vector<std::pair<int, int>>& edges,
                     const std::vector<double>& depth, const std::vector<int>& label,
                     int brightest);

// The paper's future work (Section VI), cutting = "local": each connected region of cluster
// `brightest` (vertices joined by mesh edges inside the cluster) gets Eq. (2) over its own border
// edges only, so that two bright parts standing at different heights are each lowered by their
// own step. Returns the delta of each vertex: 0 outside the cluster and for a region with no
// border edge.
std::vector<double> cutting_delta_local(const std::vector<std::pair<int, int>>& edges,
                                        const std::vector<double>& depth,
                                        const std::vector<int>& label, int brightest);

// Lowers every vertex of cluster `brightest` by delta.
void lower_cluster(std::vector<double>& depth, const std::vector<int>& label, int brightest,
                   double delta);

}  // namespace shadescan
