#include "pipeline/paper/mesh_boundary.hpp"

#include <algorithm>
#include <utility>

namespace shadescan {

std::vector<EdgeUse> edge_uses(const std::vector<std::array<int, 3>>& faces, std::size_t n_points) {
  // A radix sort of the sides by (low, high) in two stable counting passes, high first: no
  // comparisons, so none of the mispredicted branches a sort of each vertex's few sides costs
  // (that was still 7 % of the whole `paper` frame at 1080p). A side is kept as
  // 2 * corner + (1 if it runs high -> low), so that a face's direction stays known.
  const auto offsets = [n_points](std::vector<int>& count) {
    int total = 0;
    for (std::size_t v = 0; v <= n_points; ++v) total += std::exchange(count[v], total);
  };
  std::vector<int> by_high_at(n_points + 1, 0), by_low_at(n_points + 1, 0);
  for (const auto& f : faces) {
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3];
      ++by_low_at[static_cast<std::size_t>(std::min(a, b))];
      ++by_high_at[static_cast<std::size_t>(std::max(a, b))];
    }
  }
  offsets(by_low_at);
  offsets(by_high_at);
  const std::vector<int> low_start = by_low_at;  // each low's first slot, before the fill moves it
  std::vector<int> by_high(3 * faces.size());
  for (const auto& f : faces) {
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3];
      by_high[static_cast<std::size_t>(by_high_at[static_cast<std::size_t>(std::max(a, b))]++)] =
          2 * std::min(a, b) + (a > b ? 1 : 0);
    }
  }
  std::vector<int> sides(by_high.size());
  for (std::size_t h = 0, k = 0; h < n_points; ++h) {
    for (const int end = by_high_at[h]; static_cast<int>(k) < end; ++k) {
      const int low = by_high[k] / 2;
      sides[static_cast<std::size_t>(by_low_at[static_cast<std::size_t>(low)]++)] =
          2 * static_cast<int>(h) + (by_high[k] & 1);
    }
  }
  std::vector<EdgeUse> out;
  out.reserve(sides.size() / 2 + 8);
  for (std::size_t v = 0; v < n_points; ++v) {
    const auto first = sides.begin() + low_start[v], last = sides.begin() + low_start[v + 1];
    for (auto it = first; it != last; ++it) {
      const int low = static_cast<int>(v), high = *it / 2;
      if (it != first && *(it - 1) / 2 == high) {
        ++out.back().faces;
        continue;
      }
      const bool reversed = (*it & 1) != 0;
      out.push_back({low, high, reversed ? high : low, reversed ? low : high, 1});
    }
  }
  return out;
}

std::vector<std::pair<int, int>> open_sides(const std::vector<std::array<int, 3>>& faces) {
  int n = 0;
  for (const auto& f : faces) n = std::max({n, f[0] + 1, f[1] + 1, f[2] + 1});
  std::vector<std::pair<int, int>> open;
  for (const auto& e : edge_uses(faces, static_cast<std::size_t>(n))) {
    if (e.faces == 1) open.emplace_back(e.from, e.to);
  }
  return open;
}

std::vector<char> boundary_vertices(const PlanarMesh& mesh) {
  std::vector<char> out(mesh.points.size(), 0);
  for (const auto& e : edge_uses(mesh.faces, mesh.points.size())) {
    if (e.faces != 1) continue;
    out[static_cast<std::size_t>(e.low)] = 1;
    out[static_cast<std::size_t>(e.high)] = 1;
  }
  return out;
}

}  // namespace shadescan
