// AnalyzeMesh: edge topology, shells and self-intersections.

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "meshes/internal/edges.h"
#include "meshes/internal/geometry.h"
#include "meshes/internal/mesh_index.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {
namespace {

int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

MeshLoadReport AnalyzeMesh(const TriangleMesh& mesh) {
  return internal::AnalyzeMesh(mesh, nullptr);
}

MeshLoadReport internal::AnalyzeMesh(const TriangleMesh& mesh, MeshIndex* index) {
  MeshLoadReport r;
  // Edges by vertex index; a used-twice edge is consistent when its two uses run opposite ways.
  {
    EdgeGroups local;
    EdgeGroups& edges = index != nullptr ? index->edges : local;
    edges = internal::GroupEdges(mesh);
    for (int g = 0; g < edges.num_groups(); ++g) {
      const int b = edges.group_begin[g], e = edges.group_begin[g + 1];
      int sum = 0;  // +1 per use from the lower to the higher vertex, -1 otherwise
      for (int i = b; i < e; ++i) {
        const int s = edges.slots[i];
        sum += internal::SlotStart(mesh, s) < internal::SlotEnd(mesh, s) ? 1 : -1;
      }
      const int n = e - b;
      if (n == 1) ++r.boundary_edges;
      if (n >= 3) ++r.non_manifold_edges;
      if (n == 2 && sum != 0) ++r.inconsistent_edges;
    }
  }
  // Shells: connected components of triangles through shared vertex indices.
  std::vector<int> parent(mesh.num_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const int a = FindRoot(parent, mesh.triangles(0, t));
    for (int k = 1; k < 3; ++k) {
      const int b = FindRoot(parent, mesh.triangles(k, t));
      if (a != b) parent[b] = a;
    }
  }
  std::vector<char> is_root(mesh.num_vertices(), 0);
  for (int t = 0; t < mesh.num_triangles(); ++t)
    is_root[FindRoot(parent, mesh.triangles(0, t))] = 1;
  r.shells = static_cast<int>(std::count(is_root.begin(), is_root.end(), 1));
  // Threads only pay off on larger meshes; the result does not depend on them.
  const int threads = mesh.num_triangles() >= 20000 ? internal::AvailableThreads() : 1;
  const internal::SelfIntersectionCount crossings = internal::CountSelfIntersections(
      mesh, internal::SelfIntersectionWorkBudget(mesh.num_triangles()), std::min(threads, 8),
      index != nullptr ? &index->triangle_tree : nullptr);
  r.self_intersections = crossings.count;
  r.self_intersections_complete = crossings.complete;
  r.closed = r.boundary_edges == 0 && r.non_manifold_edges == 0 && r.inconsistent_edges == 0 &&
             mesh.num_triangles() > 0;
  r.watertight = r.closed && r.self_intersections == 0 && crossings.complete;
  if (r.boundary_edges > 0) {
    r.warnings.push_back("open surface: " + std::to_string(r.boundary_edges) + " boundary edges");
  }
  if (r.non_manifold_edges > 0) {
    r.warnings.push_back(std::to_string(r.non_manifold_edges) +
                         " non-manifold edges (used by 3 or more triangles)");
  }
  if (r.inconsistent_edges > 0) {
    r.warnings.push_back(std::to_string(r.inconsistent_edges) +
                         " edges with inconsistent triangle orientation");
  }
  if (!crossings.complete) {
    r.warnings.push_back("at least " + std::to_string(r.self_intersections) +
                         " self-intersecting triangle pairs (check stopped after " +
                         std::to_string(crossings.work) +
                         " pair tests: many triangles overlap one another)");
  } else if (r.self_intersections > 0) {
    r.warnings.push_back(std::to_string(r.self_intersections) +
                         " self-intersecting triangle pairs");
  }
  if (r.shells > 1) r.warnings.push_back(std::to_string(r.shells) + " separate shells");
  return r;
}

}  // namespace trigrasp::meshes
