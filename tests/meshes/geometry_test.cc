// Private geometry helpers: the AABB tree is the median-split tree whatever the thread count.
#include "meshes/internal/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "meshes/internal/large_buffer.h"
#include "meshes/internal/nearest_triangle.h"

namespace trigrasp::meshes::internal {
namespace {

// The tree's definition built the plain way: depth-first, left subtree first; a node's box
// bounds its boxes; split at the median centre along the longest side of the centres' box.
struct Reference {
  std::vector<AabbTree::Node> nodes;
  std::vector<int> order;
  int Build(const std::vector<Eigen::AlignedBox3d>& boxes, int begin, int end, int depth) {
    const int index = static_cast<int>(nodes.size());
    nodes.emplace_back();
    Eigen::AlignedBox3d box, centres;
    for (int i = begin; i < end; ++i) {
      box.extend(boxes[order[i]]);
      centres.extend(boxes[order[i]].center());
    }
    nodes[index].box = box;
    if (end - begin <= AabbTree::kLeafSize || depth >= AabbTree::kMaxDepth - 2) {
      nodes[index].begin = begin;
      nodes[index].end = end;
      return index;
    }
    int axis = 0;
    centres.sizes().maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    std::nth_element(
        order.begin() + begin, order.begin() + mid, order.begin() + end,
        [&](int a, int b) { return boxes[a].center()[axis] < boxes[b].center()[axis]; });
    const int left = Build(boxes, begin, mid, depth + 1);
    const int right = Build(boxes, mid, end, depth + 1);
    nodes[index].left = left;
    nodes[index].right = right;
    return index;
  }
};

TEST(AabbTreeTest, EqualsTheReferenceBuildForAnyThreadCount) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), size(0, 0.05);
  for (const int n : {1, 3, 4, 5, 9, 17, 100, 1000, 12345}) {
    std::vector<Eigen::AlignedBox3d> boxes(n);
    for (auto& b : boxes) {
      const Eigen::Vector3d c(u(rng), u(rng), 0.1 * u(rng));
      const Eigen::Vector3d h(size(rng), size(rng), size(rng));
      b = Eigen::AlignedBox3d(c - h, c + h);
    }
    if (n > 50) boxes[7] = boxes[3];  // duplicate centres: ties in the median split
    Reference ref;
    ref.order.resize(n);
    std::iota(ref.order.begin(), ref.order.end(), 0);
    ref.Build(boxes, 0, n, 0);
    for (const int threads : {1, 2, 3, 8}) {
      SCOPED_TRACE(::testing::Message() << n << " boxes, " << threads << " threads");
      const AabbTree tree(boxes, threads);
      ASSERT_EQ(tree.nodes().size(), ref.nodes.size());
      EXPECT_EQ(tree.order(), ref.order);
      for (size_t i = 0; i < ref.nodes.size(); ++i) {
        const auto &a = tree.nodes()[i], &b = ref.nodes[i];
        EXPECT_EQ(a.left, b.left);
        EXPECT_EQ(a.right, b.right);
        EXPECT_EQ(a.begin, b.begin);
        EXPECT_EQ(a.end, b.end);
        EXPECT_EQ(a.box.min(), b.box.min());
        EXPECT_EQ(a.box.max(), b.box.max());
      }
    }
  }
}

// The tree's nearest-first search against a scan of every triangle: the same squared distance
// (each candidate is computed by the same ClosestPointOnTriangle, so exactly), and a closest
// point at that distance; with a bound below the distance, nothing is found.
TEST(LargeBufferTest, LargeArraysAreHugePageAlignedAndBehaveAsVectors) {
  // Below the threshold: the standard allocator; from it up: 2 MiB-aligned storage. Either way
  // the vector keeps what is written through resizes, copies and growth.
  for (const std::size_t n : {std::size_t{1000}, kLargeBufferBytes / sizeof(double) + 7}) {
    LargeVector<double> v(n);
    if (n * sizeof(double) >= kLargeBufferBytes) {
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePageBytes, 0u);
    }
    std::iota(v.begin(), v.end(), 0.5);
    LargeVector<double> copy = v;
    copy.resize(2 * n);
    copy.push_back(-1);
    ASSERT_EQ(copy.size(), 2 * n + 1);
    EXPECT_TRUE(std::equal(v.begin(), v.end(), copy.begin()));
    EXPECT_EQ(copy.back(), -1);
    EXPECT_EQ(copy[n - 1], static_cast<double>(n - 1) + 0.5);
  }
  // Elements with constructors are still constructed.
  const LargeVector<Eigen::AlignedBox3d> boxes(4);
  for (const auto& b : boxes) EXPECT_TRUE(b.isEmpty());
}

TEST(NearestTriangleTreeTest, EqualsTheScanOfEveryTriangle) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TriangleMesh mesh;  // a soup of 300 random triangles
  mesh.vertices.resize(3, 900);
  mesh.triangles.resize(3, 300);
  for (int i = 0; i < 900; ++i) mesh.vertices.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
  for (int t = 0; t < 300; ++t)
    mesh.triangles.col(t) = Eigen::Vector3i(3 * t, 3 * t + 1, 3 * t + 2);
  for (int threads : {1, 3}) {
    const NearestTriangleTree tree(mesh, threads);
    for (int q = 0; q < 200; ++q) {
      const Eigen::Vector3d p(2 * u(rng), 2 * u(rng), 2 * u(rng));
      double best = std::numeric_limits<double>::infinity();
      for (int t = 0; t < 300; ++t) {
        TriangleFeature f;
        const Eigen::Vector3d c = ClosestPointOnTriangle(
            p, mesh.vertices.col(mesh.triangles(0, t)), mesh.vertices.col(mesh.triangles(1, t)),
            mesh.vertices.col(mesh.triangles(2, t)), &f);
        best = std::min(best, (c - p).squaredNorm());
      }
      const NearestTriangle found = tree.Find(p, std::numeric_limits<double>::infinity());
      ASSERT_GE(found.slot, 0);
      EXPECT_EQ(found.d2, best);
      EXPECT_NEAR((found.point - p).squaredNorm(), best, 1e-14);
      EXPECT_GE(tree.tree().order()[found.slot], 0);
      const NearestTriangle bounded = tree.Find(p, 0.5 * best);
      EXPECT_EQ(bounded.slot, -1);
      EXPECT_EQ(bounded.d2, 0.5 * best);
    }
  }
}

}  // namespace
}  // namespace trigrasp::meshes::internal
