// The only translation unit that sees CGAL: its headers cost ~18 s to compile and none of its
// types leave this file.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <numeric>
#include <unordered_map>

#include "mesh.hpp"

namespace shadescan {
namespace {

struct FaceInfo {
  int nesting_level = -1;
  // Odd levels are inside: the outer ring is crossed once, a hole twice, an island in it thrice.
  bool in_domain() const { return nesting_level % 2 == 1; }
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using FaceBaseInfo = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, FaceBaseInfo>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Exact_predicates_tag: a self-touching or self-crossing outline gets intersection vertices
// instead of a precondition failure.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using FaceHandle = Cdt::Face_handle;

// CGAL 5.5 has no mark_domain_in_triangulation (5.6 does): this is the nesting-level walk of
// CGAL's polygon_triangulation example. Flood each level up to the constrained edges, then step
// across them into the next level.
void mark_level(Cdt& cdt, FaceHandle start, int level, std::deque<Cdt::Edge>& border) {
  if (start->info().nesting_level != -1) return;
  std::deque<FaceHandle> queue{start};
  while (!queue.empty()) {
    FaceHandle f = queue.front();
    queue.pop_front();
    if (f->info().nesting_level != -1) continue;
    f->info().nesting_level = level;
    for (int i = 0; i < 3; ++i) {
      FaceHandle n = f->neighbor(i);
      if (n->info().nesting_level != -1) continue;
      if (cdt.is_constrained(Cdt::Edge(f, i))) {
        border.emplace_back(f, i);
      } else {
        queue.push_back(n);
      }
    }
  }
}

void mark_domains(Cdt& cdt) {
  std::deque<Cdt::Edge> border;
  mark_level(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    const Cdt::Edge e = border.front();
    border.pop_front();
    FaceHandle n = e.first->neighbor(e.second);
    if (n->info().nesting_level == -1) {
      mark_level(cdt, n, e.first->info().nesting_level + 1, border);
    }
  }
}

// A vertex where two parts of the outline touch carries two fans of faces joined only at it;
// OpenMesh and every consumer of a manifold mesh need one vertex per fan.
void split_pinched_vertices(PlanarMesh& m) {
  const int n = static_cast<int>(m.points.size());
  std::vector<std::vector<int>> faces_of(n);
  for (int f = 0; f < static_cast<int>(m.faces.size()); ++f) {
    for (int v : m.faces[f]) faces_of[v].push_back(f);
  }
  std::vector<int> parent;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (int v = 0; v < n; ++v) {
    const auto& fs = faces_of[v];
    if (fs.size() < 2) continue;
    parent.resize(fs.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::unordered_map<int, int> first_face_with;  // neighbour vertex -> local face index
    for (int i = 0; i < static_cast<int>(fs.size()); ++i) {
      for (int w : m.faces[fs[i]]) {
        if (w == v) continue;
        auto [it, fresh] = first_face_with.try_emplace(w, i);
        if (!fresh) parent[find(i)] = find(it->second);
      }
    }
    std::unordered_map<int, int> copy_of_group;
    const int keep = find(0);
    for (int i = 0; i < static_cast<int>(fs.size()); ++i) {
      const int g = find(i);
      if (g == keep) continue;
      auto [it, fresh] = copy_of_group.try_emplace(g, static_cast<int>(m.points.size()));
      if (fresh) m.points.push_back(m.points[v]);
      for (int& corner : m.faces[fs[i]]) {
        if (corner == v) corner = it->second;
      }
    }
  }
}

void collect_edges(PlanarMesh& m) {
  m.edges.clear();
  m.edges.reserve(m.faces.size() * 3);
  for (const auto& f : m.faces) {
    for (int i = 0; i < 3; ++i) {
      m.edges.emplace_back(std::min(f[i], f[(i + 1) % 3]), std::max(f[i], f[(i + 1) % 3]));
    }
  }
  std::sort(m.edges.begin(), m.edges.end());
  m.edges.erase(std::unique(m.edges.begin(), m.edges.end()), m.edges.end());
}

}  // namespace

PlanarMesh triangulate(const VertexSet& vertices) {
  // Identical input points (rings that touch, a grid point on a ring) become one CDT vertex.
  std::vector<int> unique_of(vertices.points.size());
  std::vector<std::pair<Kernel::Point_2, int>> unique_points;
  {
    std::unordered_map<std::uint64_t, int> seen;
    for (std::size_t i = 0; i < vertices.points.size(); ++i) {
      const auto& p = vertices.points[i];
      std::uint64_t key = 0;
      static_assert(sizeof(float) * 2 == sizeof key);
      std::memcpy(&key, &p, sizeof key);
      auto [it, fresh] = seen.try_emplace(key, static_cast<int>(unique_points.size()));
      if (fresh) unique_points.emplace_back(Kernel::Point_2(p.x, p.y), it->second);
      unique_of[i] = it->second;
    }
  }

  Cdt cdt;
  cdt.insert(unique_points.begin(), unique_points.end());  // spatially sorted bulk insertion
  std::vector<Cdt::Vertex_handle> handle(unique_points.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    handle[v->info()] = v;
  }
  for (const auto& [a, b] : vertices.segments) {
    const int ua = unique_of[a], ub = unique_of[b];
    if (ua != ub) cdt.insert_constraint(handle[ua], handle[ub]);
  }
  mark_domains(cdt);

  // Number only the vertices of inside faces, so that every output point is used by a face.
  // Constraint intersections appear here as vertices of their own.
  PlanarMesh m;
  std::unordered_map<Cdt::Vertex_handle, int> index;
  auto index_of = [&](Cdt::Vertex_handle v) {
    auto [it, fresh] = index.try_emplace(v, static_cast<int>(m.points.size()));
    if (fresh) {
      m.points.emplace_back(static_cast<float>(v->point().x()),
                            static_cast<float>(v->point().y()));
    }
    return it->second;
  };
  for (FaceHandle f : cdt.finite_face_handles()) {
    if (!f->info().in_domain()) continue;
    m.faces.push_back({index_of(f->vertex(0)), index_of(f->vertex(1)), index_of(f->vertex(2))});
  }
  split_pinched_vertices(m);
  collect_edges(m);
  return m;
}

}  // namespace shadescan
