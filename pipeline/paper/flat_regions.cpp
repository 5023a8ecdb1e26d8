#include "pipeline/paper/flat_regions.hpp"

#include "base/union_find.hpp"

namespace shadescan {

std::vector<double> flat_regions(const PlanarMesh& mesh, const std::vector<double>& level) {
  const int n = static_cast<int>(level.size());
  UnionFind plateaus(n);
  const auto find = [&](int v) { return plateaus.find(v); };
  std::vector<char> on_plateau(n, 0);
  for (const auto& f : mesh.faces) {
    if (level[f[0]] != level[f[1]] || level[f[1]] != level[f[2]]) continue;
    for (int v : f) on_plateau[v] = 1;
    plateaus.unite(f[1], f[0]);
    plateaus.unite(f[2], f[0]);
  }

  // Steps 1-2: every edge leaving a plateau keeps the differing neighbour's level.
  std::vector<double> sum(n, 0);
  std::vector<int> count(n, 0);
  for (const auto& [a, b] : mesh.edges) {
    if (level[a] == level[b]) continue;
    if (on_plateau[a]) {
      sum[find(a)] += level[b];
      ++count[find(a)];
    }
    if (on_plateau[b]) {
      sum[find(b)] += level[a];
      ++count[find(b)];
    }
  }

  // Step 3: the whole plateau takes the mean of what was kept.
  std::vector<double> depth(level);
  for (int v = 0; v < n; ++v) {
    if (!on_plateau[v]) continue;
    const int root = find(v);
    if (count[root] > 0) depth[v] = sum[root] / count[root];
  }
  return depth;
}

}  // namespace shadescan
