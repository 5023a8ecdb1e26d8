#include "pipeline/paper/mesh_boundary.hpp"

#include <algorithm>
#include <utility>

namespace shadescan {

std::vector<char> boundary_vertices(const PlanarMesh& mesh) {
  std::vector<std::pair<int, int>> sides;
  sides.reserve(mesh.faces.size() * 3);
  for (const auto& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) sides.push_back(std::minmax(f[k], f[(k + 1) % 3]));
  }
  std::sort(sides.begin(), sides.end());
  std::vector<char> out(mesh.points.size(), 0);
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i + 1;
    while (j < sides.size() && sides[j] == sides[i]) ++j;
    if (j - i == 1) {
      out[static_cast<std::size_t>(sides[i].first)] = 1;
      out[static_cast<std::size_t>(sides[i].second)] = 1;
    }
    i = j;
  }
  return out;
}

}  // namespace shadescan
