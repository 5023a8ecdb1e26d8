#include "pipeline/paper/mesh_boundary.hpp"

#include <algorithm>
#include <tuple>

namespace shadescan {

std::vector<std::pair<int, int>> open_sides(const std::vector<std::array<int, 3>>& faces) {
  // Each side keyed by its undirected edge, so that the two faces sharing it sort together.
  std::vector<std::tuple<int, int, int, int>> sides;  // low, high, from, to
  sides.reserve(faces.size() * 3);
  for (const auto& f : faces) {
    for (int k = 0; k < 3; ++k) {
      const int u = f[k], v = f[(k + 1) % 3];
      sides.emplace_back(std::min(u, v), std::max(u, v), u, v);
    }
  }
  std::sort(sides.begin(), sides.end());
  std::vector<std::pair<int, int>> open;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i + 1;
    const auto same_edge = [&](std::size_t a, std::size_t b) {
      return std::get<0>(sides[a]) == std::get<0>(sides[b]) &&
             std::get<1>(sides[a]) == std::get<1>(sides[b]);
    };
    while (j < sides.size() && same_edge(i, j)) ++j;
    if (j - i == 1) open.emplace_back(std::get<2>(sides[i]), std::get<3>(sides[i]));
    i = j;
  }
  return open;
}

std::vector<char> boundary_vertices(const PlanarMesh& mesh) {
  std::vector<char> out(mesh.points.size(), 0);
  for (const auto& [u, v] : open_sides(mesh.faces)) {
    out[static_cast<std::size_t>(u)] = 1;
    out[static_cast<std::size_t>(v)] = 1;
  }
  return out;
}

}  // namespace shadescan
