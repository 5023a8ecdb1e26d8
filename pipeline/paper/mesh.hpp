#pragma once
// Stage 3, mesh generation (Section IV-C).

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "pipeline/paper/vertices.hpp"

namespace shadescan {

// A triangle mesh in the image plane (x = column, y = row).
struct PlanarMesh {
  std::vector<cv::Point2f> points;
  // Counter-clockwise in image coordinates (y down), i.e. clockwise as a viewer sees the image.
  std::vector<std::array<int, 3>> faces;
  std::vector<std::pair<int, int>> edges;  // every undirected edge once, first < second
};

// Constrained Delaunay triangulation of the vertices with the rings as constraints; only faces
// inside the outline (outside every hole) are kept, every kept point is used by a face, and a
// vertex where two parts of the outline touch is split so that the mesh stays manifold.
PlanarMesh triangulate(const VertexSet& vertices);

}  // namespace shadescan
