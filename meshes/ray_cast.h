#pragma once
// Ray casting against triangle meshes (Embree 3) and the hit record shared with primitives.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {

namespace internal {
struct EdgeGroups;
}  // namespace internal

/// First intersection of a ray with a surface. All vectors in the object frame O.
struct RayHit {
  double t = 0;  ///< distance from the ray origin along the unit direction (metres).
  Eigen::Vector3d p_OH = Eigen::Vector3d::Zero();  ///< hit point.
  /// Unit outward normal of the hit triangle (analytic primitives: the exact normal).
  Eigen::Vector3d face_normal = Eigen::Vector3d::Zero();
  /// Unit outward smooth normal: area-weighted vertex normals interpolated with the barycentrics
  /// (per triangle corner, averaging only incident faces within kSmoothNormalCreaseAngle of the
  /// hit face, so box edges stay sharp). Analytic primitives: the exact normal.
  Eigen::Vector3d smooth_normal = Eigen::Vector3d::Zero();
  int triangle = -1;  ///< hit triangle index; -1 for an analytic primitive.
  /// (u, v): p = (1-u-v) v0 + u v1 + v v2 of the hit triangle; zero for a primitive.
  Eigen::Vector2d barycentric = Eigen::Vector2d::Zero();
};

/// Faces whose normals differ by more than this angle (radians) are not averaged into each
/// other's smooth normal (60 degrees).
inline constexpr double kSmoothNormalCreaseAngle = 1.0471975511965976;

/// @brief Embree 3 BVH over a triangle mesh; immutable after construction, thread-safe queries.
///
/// Each CastRay call uses its own intersect context; no allocation per call.
/// Copies share the same (immutable) scenes. Two scenes: Embree's robust (watertight) traversal,
/// and for closed meshes also its default one, 15-22 % faster but letting a ray aimed exactly
/// at a shared edge slip through now and then. A ray from outside the bounding box of a closed
/// mesh goes to the default scene first and keeps its hit only if it is a front face (a ray that
/// slipped into the object hits a back face next); every other ray, or result, is cast robustly.
/// If the robust pass slips too (rays through a vertex), a parallel ray 1e-5 bounding-box
/// diagonals aside finds the vertex's triangle, and the original ray is refined against it.
class MeshRayCaster {
 public:
  /// @brief Builds the BVHs (one-thread Embree device; robust scene at high build quality, the
  /// first-pass scene of a closed mesh at medium).
  /// @throws std::invalid_argument if the mesh is invalid (see ValidateMesh).
  explicit MeshRayCaster(const TriangleMesh& mesh);
  /// Same, sharing the (immutable) mesh instead of copying it.
  explicit MeshRayCaster(std::shared_ptr<const TriangleMesh> mesh);
  /// Same, reusing the mesh's edge groups (internal; null: grouped here).
  MeshRayCaster(std::shared_ptr<const TriangleMesh> mesh, const internal::EdgeGroups* edges);

  /// @brief First hit of the ray origin + t * dir/|dir| with 0 <= t <= t_max.
  /// @param[in] dir any non-zero direction (normalised internally).
  /// @return std::nullopt on a miss, or for a zero / non-finite direction.
  std::optional<RayHit> CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                double t_max = std::numeric_limits<double>::infinity()) const;

  /// Smooth outward normal at barycentrics (u, v) of `triangle` (see RayHit::smooth_normal).
  Eigen::Vector3d SmoothNormal(int triangle, const Eigen::Vector2d& barycentric) const;

  /// Unit outward normal of `triangle` (zero vector for a zero-area triangle).
  Eigen::Vector3d FaceNormal(int triangle) const;

  /// The mesh the BVH was built on.
  const TriangleMesh& mesh() const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace trigrasp::meshes
