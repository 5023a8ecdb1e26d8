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
#include <unordered_map>
#include <vector>

#include "base/union_find.hpp"
#include "pipeline/paper/mesh.hpp"
#include "pipeline/paper/mesh_boundary.hpp"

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
// The faces of one level are found in any order (a stack, cheaper than CGAL's queue); the levels
// themselves come from `border`, which stays first in, first out.
void mark_level(Cdt& cdt, FaceHandle start, int level, std::deque<Cdt::Edge>& border,
                std::vector<FaceHandle>& stack) {
  if (start->info().nesting_level != -1) return;
  stack.assign(1, start);
  while (!stack.empty()) {
    FaceHandle f = stack.back();
    stack.pop_back();
    if (f->info().nesting_level != -1) continue;
    f->info().nesting_level = level;
    for (int i = 0; i < 3; ++i) {
      FaceHandle n = f->neighbor(i);
      if (n->info().nesting_level != -1) continue;
      if (cdt.is_constrained(Cdt::Edge(f, i))) {
        border.emplace_back(f, i);
      } else {
        stack.push_back(n);
      }
    }
  }
}

void mark_domains(Cdt& cdt) {
  std::deque<Cdt::Edge> border;
  std::vector<FaceHandle> stack;
  stack.reserve(static_cast<std::size_t>(cdt.number_of_faces()) + 8);
  mark_level(cdt, cdt.infinite_face(), 0, border, stack);
  while (!border.empty()) {
    const Cdt::Edge e = border.front();
    border.pop_front();
    FaceHandle n = e.first->neighbor(e.second);
    if (n->info().nesting_level == -1) {
      mark_level(cdt, n, e.first->info().nesting_level + 1, border, stack);
    }
  }
}

// A vertex where two parts of the outline touch carries two fans of faces joined only at it;
// OpenMesh and every consumer of a manifold mesh need one vertex per fan. Such a vertex has more
// than two boundary edges, which finds the rare ones cheaply; each of them is then split, one copy
// per fan. Returns whether any vertex was split.
bool split_pinched_vertices(PlanarMesh& m, const std::vector<EdgeUse>& edges) {
  std::vector<int> boundary_degree(m.points.size(), 0);
  for (const auto& e : edges) {
    if (e.faces == 1) ++boundary_degree[e.low], ++boundary_degree[e.high];
  }
  std::vector<int> pinched;
  for (int v = 0; v < static_cast<int>(boundary_degree.size()); ++v) {
    if (boundary_degree[v] > 2) pinched.push_back(v);
  }
  if (pinched.empty()) return false;

  for (int v : pinched) {
    std::vector<int> fs;  // the faces around v
    for (int f = 0; f < static_cast<int>(m.faces.size()); ++f) {
      if (std::find(m.faces[f].begin(), m.faces[f].end(), v) != m.faces[f].end()) fs.push_back(f);
    }
    // Faces around v that share an edge v-w belong to one fan.
    UnionFind fans(static_cast<int>(fs.size()));
    const auto root = [&](int x) { return fans.find(x); };
    for (std::size_t i = 0; i < fs.size(); ++i) {
      for (std::size_t j = i + 1; j < fs.size(); ++j) {
        int shared = 0;
        for (int a : m.faces[fs[i]]) {
          for (int b : m.faces[fs[j]]) shared += a == b;
        }
        if (shared >= 2) fans.unite(static_cast<int>(i), static_cast<int>(j));
      }
    }
    std::vector<std::pair<int, int>> copy_of_fan;  // fan root -> new vertex
    const int keep = root(0);
    for (std::size_t i = 0; i < fs.size(); ++i) {
      const int r = root(static_cast<int>(i));
      if (r == keep) continue;
      auto it = std::find_if(copy_of_fan.begin(), copy_of_fan.end(),
                             [&](const auto& c) { return c.first == r; });
      if (it == copy_of_fan.end()) {
        copy_of_fan.emplace_back(r, static_cast<int>(m.points.size()));
        m.points.push_back(m.points[v]);
        it = copy_of_fan.end() - 1;
      }
      for (int& corner : m.faces[fs[i]]) {
        if (corner == v) corner = it->second;
      }
    }
  }
  return true;
}

void set_edges(PlanarMesh& m, const std::vector<EdgeUse>& edges) {
  m.edges.clear();
  m.edges.reserve(edges.size());
  for (const auto& e : edges) m.edges.emplace_back(e.low, e.high);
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
  // Fewer than three points, or all on one line (a speck of a few pixels simplifies to that):
  // the triangulation has no faces, and its infinite "face" has no neighbours to walk.
  if (cdt.dimension() < 2) return {};
  mark_domains(cdt);

  // Number only the vertices of inside faces, so that every output point is used by a face.
  // Constraint intersections appear here as vertices of their own. The info field, no longer
  // needed for the input order, holds the output index (-1 = not yet numbered).
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = -1;
  PlanarMesh m;
  m.points.reserve(unique_points.size());
  m.faces.reserve(unique_points.size() * 2);
  auto index_of = [&](Cdt::Vertex_handle v) {
    if (v->info() < 0) {
      v->info() = static_cast<int>(m.points.size());
      m.points.emplace_back(static_cast<float>(v->point().x()), static_cast<float>(v->point().y()));
    }
    return v->info();
  };
  for (FaceHandle f : cdt.finite_face_handles()) {
    if (!f->info().in_domain()) continue;
    m.faces.push_back({index_of(f->vertex(0)), index_of(f->vertex(1)), index_of(f->vertex(2))});
  }
  auto edges = edge_uses(m.faces, m.points.size());
  if (split_pinched_vertices(m, edges)) edges = edge_uses(m.faces, m.points.size());
  set_edges(m, edges);
  return m;
}

}  // namespace shadescan
