// Edge groups against a sort of all edge keys.
#include "meshes/internal/edges.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>
#include <vector>

#include "meshes/primitives.h"
#include "meshes/procedural.h"

namespace trigrasp::meshes::internal {
namespace {

void ExpectGroupsMatchSortedKeys(const TriangleMesh& mesh) {
  std::vector<std::tuple<int, int, int>> keys;  // (low, high, slot)
  for (int s = 0; s < 3 * mesh.num_triangles(); ++s) {
    const int a = SlotStart(mesh, s), b = SlotEnd(mesh, s);
    keys.emplace_back(std::min(a, b), std::max(a, b), s);
  }
  std::sort(keys.begin(), keys.end());
  const EdgeGroups g = GroupEdges(mesh);
  ASSERT_EQ(g.slots.size(), keys.size());
  int groups = 0;
  for (size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ(g.slots[i], std::get<2>(keys[i])) << i;
    if (i == 0 || std::get<0>(keys[i]) != std::get<0>(keys[i - 1]) ||
        std::get<1>(keys[i]) != std::get<1>(keys[i - 1])) {
      ASSERT_LT(groups, g.num_groups());
      EXPECT_EQ(g.group_begin[groups], static_cast<int>(i));
      ++groups;
    }
  }
  EXPECT_EQ(groups, g.num_groups());
  EXPECT_EQ(g.group_begin.back(), static_cast<int>(keys.size()));
}

TEST(EdgeGroupsTest, MatchSortedEdgeKeys) {
  ExpectGroupsMatchSortedKeys(Tessellate(Primitive{Sphere{0.05}}, 16));
  ExpectGroupsMatchSortedKeys(MakeCup());
  // Random triangles over few vertices: non-manifold, repeated and degenerate edges.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> v(0, 9);
  TriangleMesh m;
  m.vertices = Eigen::Matrix3Xd::Random(3, 10);
  m.triangles.resize(3, 200);
  for (int t = 0; t < 200; ++t) m.triangles.col(t) = Eigen::Vector3i(v(rng), v(rng), v(rng));
  ExpectGroupsMatchSortedKeys(m);
}

}  // namespace
}  // namespace trigrasp::meshes::internal
