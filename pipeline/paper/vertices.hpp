#pragma once
// Stage 2, vertex generation (Section IV-B).

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "pipeline/paper/outline.hpp"
#include "pipeline/params.hpp"

namespace shadescan {

struct VertexSet {
  std::vector<cv::Point2f> points;  // the simplified rings first, then the interior grid
  // Constraint segments (indices into points): every edge of every simplified ring.
  std::vector<std::pair<int, int>> segments;
  int ring_points = 0;  // points[0, ring_points) lie on the outline
};

// Douglas-Peucker (dp_epsilon) on every ring, plus grid points every grid_step px strictly inside
// the simplified outline and at least grid_step / 2 from it, so that no sliver triangles appear.
VertexSet generate_vertices(const Outline& outline, const Params& params);

}  // namespace shadescan
