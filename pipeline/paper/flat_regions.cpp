#include "pipeline/paper/flat_regions.hpp"

#include <cmath>
#include <utility>

#include "base/union_find.hpp"

namespace shadescan {

namespace {

// The fringe of every large plateau joins it; see flat_regions.
void take_in_fringes(const PlanarMesh& mesh, const std::vector<double>& level, double fringe,
                     UnionFind& plateaus, std::vector<char>& on_plateau) {
  const int n = static_cast<int>(level.size());
  std::vector<double> sum(n, 0);
  std::vector<int> size(n, 0);
  for (int v = 0; v < n; ++v) {
    if (!on_plateau[v]) continue;
    sum[plateaus.find(v)] += level[v];
    ++size[plateaus.find(v)];
  }
  const auto large = [&](int v) {
    return on_plateau[v] && size[plateaus.find(v)] >= kFringePlateau;
  };
  // Decided against the plateaus as they were, so that the order of the edges does not matter
  // and a fringe does not creep outwards through itself.
  std::vector<int> joins(n, -1);
  for (const auto& [a, b] : mesh.edges) {
    for (const auto& [in, out] : {std::pair{a, b}, std::pair{b, a}}) {
      if (!large(in) || large(out)) continue;
      const int root = plateaus.find(in);
      if (std::abs(level[out] - sum[root] / size[root]) <= fringe) joins[out] = root;
    }
  }
  for (int v = 0; v < n; ++v) {
    if (joins[v] < 0) continue;
    plateaus.unite(v, joins[v]);
    on_plateau[v] = 1;
  }
}

}  // namespace

std::vector<double> flat_regions(const PlanarMesh& mesh, const std::vector<double>& level,
                                 double fringe) {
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

  if (fringe > 0) take_in_fringes(mesh, level, fringe, plateaus, on_plateau);

  // Steps 1-2: every edge leaving a plateau keeps the differing neighbour's level.
  std::vector<double> sum(n, 0);
  std::vector<int> count(n, 0);
  for (const auto& [a, b] : mesh.edges) {
    if (level[a] == level[b]) continue;
    if (on_plateau[a] && on_plateau[b] && find(a) == find(b)) continue;  // a fringe joined it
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
