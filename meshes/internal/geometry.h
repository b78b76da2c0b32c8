#pragma once
// Private geometry helpers of trigrasp::meshes: AABB tree, closest points, hulls, enclosing balls.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "meshes/internal/large_buffer.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes::internal {

/// Boxes of a mesh's elements (large-buffer storage).
using BoxVector = LargeVector<Eigen::AlignedBox3d>;

/// Flat AABB tree over boxes (one per primitive); leaves hold up to kLeafSize primitives.
class AabbTree {
 public:
  static constexpr int kLeafSize = 4;
  static constexpr int kMaxDepth = 64;

  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1;  ///< child index, or -1 for a leaf.
    int right = -1;
    int begin = 0;  ///< leaf: range in order().
    int end = 0;
  };

  AabbTree() = default;
  /// Builds by median split along the largest extent of the centroid bounds (nodes in depth-first
  /// order, left subtree first). With threads > 1, subtrees are built in parallel into the same
  /// layout: the tree does not depend on the number of threads.
  explicit AabbTree(const std::vector<Eigen::AlignedBox3d>& boxes, int threads = 1)
      : AabbTree(boxes.data(), boxes.size(), threads) {}
  explicit AabbTree(const BoxVector& boxes, int threads = 1)
      : AabbTree(boxes.data(), boxes.size(), threads) {}
  AabbTree(const Eigen::AlignedBox3d* boxes, std::size_t count, int threads);

  const LargeVector<Node>& nodes() const { return nodes_; }
  const std::vector<int>& order() const { return order_; }
  bool empty() const { return nodes_.empty(); }

 private:
  struct Item {
    double centre[3];
    int index;
  };
  void Build(const Eigen::AlignedBox3d* boxes, LargeVector<Item>& items, int begin, int end,
             int depth, int node, int threads);
  LargeVector<Node> nodes_;
  std::vector<int> order_;
};

/// Bounding boxes of the mesh triangles.
BoxVector TriangleBoxes(const TriangleMesh& mesh);

/// Which feature of a triangle the closest point lies on.
enum class TriangleFeature { kFace, kEdge01, kEdge12, kEdge20, kVertex0, kVertex1, kVertex2 };

/// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       TriangleFeature* feature);

/// Squared distance from p to the box (0 inside).
inline double SquaredDistanceToBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  Eigen::Vector3d d = (box.min() - p).cwiseMax(p - box.max()).cwiseMax(0.0);
  return d.squaredNorm();
}

/// Minimum enclosing circle of 2-D points (Welzl, deterministic shuffle). Returns centre, radius.
std::pair<Eigen::Vector2d, double> MinEnclosingCircle(const std::vector<Eigen::Vector2d>& points);

/// Minimum enclosing sphere of 3-D points (Welzl, move-to-front). Returns centre, radius.
std::pair<Eigen::Vector3d, double> MinEnclosingSphere(const std::vector<Eigen::Vector3d>& points);

/// 2-D convex hull (Andrew's monotone chain), counter-clockwise, no collinear points.
std::vector<Eigen::Vector2d> ConvexHull2d(std::vector<Eigen::Vector2d> points);

/// Minimum-area enclosing rectangle of a CCW convex polygon (rotating calipers over edges).
/// Returns the unit direction of one side (the other is its perpendicular), and the area.
struct Rectangle2d {
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();
  double area = 0;
};
Rectangle2d MinAreaRectangle(const std::vector<Eigen::Vector2d>& hull);

/// A right-handed orthonormal frame whose third column is `z` (unit); the first column is the
/// unit projection of the most perpendicular coordinate axis.
Eigen::Matrix3d FrameFromAxis(const Eigen::Vector3d& z);

/// Result of CountSelfIntersections.
struct SelfIntersectionCount {
  int count = 0;         ///< crossing pairs found (a lower bound when !complete).
  long long work = 0;    ///< bounding-box tree node pairs plus triangle pairs examined.
  bool complete = true;  ///< false: stopped after `max_work` (many overlapping triangles).
};

/// Default work budget for a mesh of `num_triangles`: kSelfIntersectionWorkPerTriangle per
/// triangle plus kSelfIntersectionWorkBase. The bundled YCB scans need 24-43 per triangle (see
/// tests/meshes/mesh_analysis_test.cc); the check is quadratic only when
/// thousands of triangles overlap one another (e.g. a fan of coincident triangles).
inline constexpr long long kSelfIntersectionWorkPerTriangle = 200;
inline constexpr long long kSelfIntersectionWorkBase = 1000000;
long long SelfIntersectionWorkBudget(long long num_triangles);

/// Self-intersecting triangle pairs (sharing no vertex index; touching does not count), over a
/// bounding-box tree; stops (complete = false) once `max_work` node and triangle pairs have been
/// examined, in depth-first order. The result does not depend on `threads`. With `tree`, the
/// bounding-box tree it built (AabbTree(TriangleBoxes(mesh))) is moved there.
SelfIntersectionCount CountSelfIntersections(const TriangleMesh& mesh, long long max_work,
                                             int threads = 1, AabbTree* tree = nullptr);

/// CPUs this process may run on (its affinity mask, e.g. 1 under `taskset -c 0`), at least 1.
int AvailableThreads();

}  // namespace trigrasp::meshes::internal
