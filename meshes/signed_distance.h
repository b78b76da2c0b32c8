#pragma once
// Point-to-mesh signed distance with an own AABB tree (FCL 0.7's is broken for meshes).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {

namespace internal {
struct MeshIndex;
}  // namespace internal

/// Signed distance of a query point to a surface, in the object frame O.
struct SignedDistanceResult {
  double distance = 0;  ///< < 0 inside, > 0 outside (metres).
  /// d(distance)/d(p): unit vector (p - closest) / distance, or the surface normal on the surface.
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Vector3d closest_point = Eigen::Vector3d::Zero();  ///< nearest surface point.
  int triangle = -1;  ///< triangle of closest_point; -1 for an analytic primitive.
};

/// @brief A lower bound of the signed distance from a banded query's value (the SignedDistance
/// overloads taking exact_below and relative_tolerance): the value itself inside the band or
/// inside the object (an inside value may only overstate the depth), else the value over
/// 1 + relative_tolerance.
inline double BandedLowerBound(double distance, double exact_below, double relative_tolerance) {
  if (distance <= 0 || distance < exact_below) return distance;
  return distance / (1.0 + relative_tolerance);
}

/// @brief Exact closest point on a triangle mesh (AABB tree, nearest-first traversal) with the
/// sign from angle-weighted pseudo-normals (Baerentzen & Aanaes 2005) of the closest feature
/// (face, edge or vertex, by vertex index).
///
/// The sign is exact for closed, consistently oriented, non-self-intersecting meshes; for open
/// meshes it is the side of the nearest surface. Immutable, thread-safe, allocation-free queries;
/// typically O(log T).
class MeshDistanceField {
 public:
  /// @throws std::invalid_argument if the mesh is invalid (see ValidateMesh).
  explicit MeshDistanceField(const TriangleMesh& mesh);
  /// Same, sharing the (immutable) mesh instead of copying it.
  explicit MeshDistanceField(std::shared_ptr<const TriangleMesh> mesh);
  /// Same, reusing the mesh's analysis (internal; may be null): its edge groups are read and its
  /// triangle tree is moved out.
  MeshDistanceField(std::shared_ptr<const TriangleMesh> mesh, internal::MeshIndex* index);

  /// Signed distance, gradient and closest point of p_OQ.
  SignedDistanceResult SignedDistance(const Eigen::Vector3d& p_OQ) const;

  /// @brief SignedDistance() where |d| < exact_below (the same result, *exact = true). Farther,
  /// the search stops once no part of the mesh can be nearer than the best point found by the
  /// factor 1 + relative_tolerance: |d| <= |distance| <= (1 + relative_tolerance) |d|, and the
  /// closest point is that surface point. The sign is then the pseudo-normal's there, exact only
  /// at the nearest point (a thin wall's far face may be found first): *exact is false, and
  /// ObjectModel settles such a sign with a ray. The cost of a far query then stays nearly
  /// constant as the mesh gets finer; an exact one grows with the resolution.
  SignedDistanceResult SignedDistance(const Eigen::Vector3d& p_OQ, double exact_below,
                                      double relative_tolerance, bool* exact) const;
  /// @brief SignedDistance() of a point nearer the surface than `bound`: true and *out set to
  /// exactly what SignedDistance(p_OQ) returns when |d| < bound; false (and *out untouched) when
  /// |d| >= bound. Its cost shrinks with the bound (only boxes nearer than it are visited).
  bool SignedDistanceWithin(const Eigen::Vector3d& p_OQ, double bound,
                            SignedDistanceResult* out) const;
  /// Unsigned distance only, pruned by `upper_bound` (returns upper_bound if nothing is closer).
  double UnsignedDistance(const Eigen::Vector3d& p_OQ,
                          double upper_bound = std::numeric_limits<double>::infinity()) const;

  /// @brief The mesh vertex deepest inside a convex polytope, e.g. a hand link's hull.
  ///
  /// The polytope is {p_S : n_f . p_S + d_f <= 0 for every column f = [n_f; d_f] of planes_S}
  /// (unit outward n_f) in its frame S; X_SO maps object-frame points into S. Only the vertices
  /// that triangles use and that lie in bounds_O (a box around the polytope in O) are examined,
  /// and only depths above min_depth are reported. Sampling the polytope's surface against the
  /// signed distance misses thin object features (a bowl rim, a blade) that poke through a
  /// face between samples; this is the other direction of the same penetration test.
  /// Allocation-free.
  struct VertexPenetration {
    /// Distance of the vertex to the polytope's boundary, min_f -(n_f . p_S + d_f); 0 if none.
    double depth = 0;
    int vertex = -1;  ///< Mesh vertex index, or -1 when no vertex is deeper than min_depth.
    int plane = -1;   ///< Column of planes_S that bounds the depth (the nearest face).
    Eigen::Vector3d p_O = Eigen::Vector3d::Zero();  ///< The vertex, object frame.
  };
  VertexPenetration DeepestVertexInside(const Eigen::Matrix4Xd& planes_S,
                                        const Eigen::Isometry3d& X_SO,
                                        const Eigen::AlignedBox3d& bounds_O,
                                        double min_depth = 0) const;

  /// @brief Appends to *out, as (value, vertex) pairs, the mesh vertices that triangles use that
  /// lie within `radius` of center_O and whose largest plane value
  /// math::MaxPlaneValue(planes_S, X_SO * vertex) is below `below`: the vertices near a convex
  /// polytope (planes as in DeepestVertexInside). Unsorted, *out not cleared. Subtrees are
  /// skipped by the ball and by a bound of the plane values (kept above round-off), so the cost
  /// grows with the tree depth and the vertices near the polytope, not with the mesh.
  /// With max_count > 0, only the max_count smallest pairs (by value, then vertex) are appended,
  /// in that order, and subtrees that cannot beat the largest of them are skipped: the cost then
  /// stops growing with the number of vertices near the polytope (a finer mesh has more).
  void VerticesNearPolytope(const Eigen::Matrix4Xd& planes_S, const Eigen::Isometry3d& X_SO,
                            const Eigen::Vector3d& center_O, double radius, double below,
                            std::vector<std::pair<double, int>>* out, int max_count = 0) const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace trigrasp::meshes
