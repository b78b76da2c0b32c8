#include "meshes/internal/edges.h"

#include <algorithm>

namespace trigrasp::meshes::internal {

EdgeGroups GroupEdges(const TriangleMesh& mesh) {
  const int nt = mesh.num_triangles(), nv = mesh.num_vertices();
  const int ns = 3 * nt;
  // Counting sort of the slots by their lower vertex (stable: slots ascend in each bucket).
  std::vector<int> start(static_cast<size_t>(nv) + 1, 0);
  for (int s = 0; s < ns; ++s) {
    ++start[std::min(SlotStart(mesh, s), SlotEnd(mesh, s)) + 1];
  }
  for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
  EdgeGroups g;
  g.slots.resize(ns);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int s = 0; s < ns; ++s) {
      g.slots[fill[std::min(SlotStart(mesh, s), SlotEnd(mesh, s))]++] = s;
    }
  }
  // Within a bucket, by the upper vertex (stable), then runs of equal upper vertex are groups.
  g.group_begin.reserve(ns / 2 + 2);
  std::vector<std::pair<int, int>> bucket;  // (upper vertex, slot)
  for (int v = 0; v < nv; ++v) {
    const int b = start[v], e = start[v + 1];
    if (b == e) continue;
    bucket.clear();
    for (int i = b; i < e; ++i) {
      const int s = g.slots[i];
      bucket.emplace_back(std::max(SlotStart(mesh, s), SlotEnd(mesh, s)), s);
    }
    std::sort(bucket.begin(), bucket.end());  // pairs: by upper vertex, then slot
    for (int i = 0; i < e - b; ++i) {
      if (i == 0 || bucket[i].first != bucket[i - 1].first) g.group_begin.push_back(b + i);
      g.slots[b + i] = bucket[i].second;
    }
  }
  g.group_begin.push_back(ns);
  return g;
}

}  // namespace trigrasp::meshes::internal
