#pragma once
// Private: the edges of a triangle mesh by vertex index, each with the triangle edges that use it.

#include <vector>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes::internal {

/// Every triangle edge (slot s = 3 t + k: triangle t from corner k to corner k + 1 mod 3)
/// grouped by the undirected edge {a, b} it lies on. Groups are ordered by (min(a, b),
/// max(a, b)); the slots of a group ascend. Built in O(T) (counting sort by the lower vertex).
struct EdgeGroups {
  std::vector<int> slots;        ///< 3 T slots, group by group.
  std::vector<int> group_begin;  ///< G + 1 offsets into slots.
  int num_groups() const { return static_cast<int>(group_begin.size()) - 1; }
};

/// @pre every index is in [0, num_vertices).
EdgeGroups GroupEdges(const TriangleMesh& mesh);

/// Vertex at the start of slot s.
inline int SlotStart(const TriangleMesh& mesh, int s) { return mesh.triangles(s % 3, s / 3); }
/// Vertex at the end of slot s.
inline int SlotEnd(const TriangleMesh& mesh, int s) {
  return mesh.triangles((s % 3 + 1) % 3, s / 3);
}

}  // namespace trigrasp::meshes::internal
