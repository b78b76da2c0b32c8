#pragma once
// The object the planner grasps: mesh, reference frame (center, torque scale), rays, distances.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "meshes/primitives.h"
#include "meshes/ray_cast.h"
#include "meshes/signed_distance.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {

class ObjectModel;
namespace internal {
struct MeshIndex;
ObjectModel ObjectFromAnalysedMesh(TriangleMesh mesh, std::string source, MeshLoadReport report,
                                   std::unique_ptr<MeshIndex> index);
}  // namespace internal

/// @brief An object model: immutable after construction, thread-safe const queries, cheap to
/// copy (copies share one immutable implementation).
///
/// Frame conventions (contract §1): everything in the mesh's own frame O. `center()` is the volume
/// centroid for a closed mesh (divergence theorem), else the area-weighted surface centroid;
/// analytic primitives: their geometric centre. `torque_scale()` is the largest distance from the
/// center to a mesh vertex; primitives: their circumradius about the geometric centre.
class ObjectModel {
 public:
  /// @brief Computes the frame and the mass properties; the ray caster (Embree) and the distance
  /// field are built once, on the first ray, distance, ray_caster() or distance_field() call
  /// (thread-safe). The mesh is analysed with AnalyzeMesh() (report()).
  /// @throws std::invalid_argument naming `source` if the mesh is invalid (see ValidateMesh).
  static ObjectModel FromMesh(TriangleMesh mesh, std::string source);
  /// Same, with the report the loader produced (keeps `degenerate_dropped`).
  static ObjectModel FromMesh(TriangleMesh mesh, std::string source, MeshLoadReport report);

  /// @brief Object backed by an analytic primitive: tessellated mesh (resolution segments) for
  /// collision / viewing, but exact rays, normals, signed distance, center, torque scale, bounds.
  /// @throws std::invalid_argument for an invalid shape.
  static ObjectModel FromPrimitive(const Primitive& primitive, std::string source,
                                   int resolution = 64);

  /// The (possibly tessellated) triangle mesh.
  const TriangleMesh& mesh() const;
  /// Where the object came from (path or spec).
  const std::string& source() const;
  /// Topology report (for a primitive: the report of its tessellation).
  const MeshLoadReport& report() const;
  /// Reference point c (contract §1).
  Eigen::Vector3d center() const;
  /// Torque scale rho (contract §1), metres.
  double torque_scale() const;
  /// Axis-aligned bounds in frame O (exact for primitives).
  Eigen::AlignedBox3d bounds() const;
  /// True when center() is a volume centroid (closed mesh or primitive).
  bool solid() const;
  /// Enclosed volume (m^3; signed volume of the mesh, 0 if it does not close).
  double volume() const;
  /// Surface area (m^2).
  double surface_area() const;
  /// Principal axes about center(): columns are unit axes (right-handed), sorted by increasing
  /// principal moment (volume inertia if solid(), else surface second moment).
  Eigen::Matrix3d principal_axes() const;
  /// Principal moments per unit density matching principal_axes() columns.
  Eigen::Vector3d principal_moments() const;

  /// @brief First hit of origin + t dir/|dir| (0 <= t <= t_max); exact for primitives.
  std::optional<RayHit> CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                double t_max = std::numeric_limits<double>::infinity()) const;

  /// @brief Signed distance (< 0 inside), gradient and closest point; exact for primitives.
  SignedDistanceResult SignedDistance(const Eigen::Vector3d& p_OQ) const;

  /// @brief Signed distance for bounds and pruning: the same as SignedDistance(p_OQ) where
  /// |d| < exact_below; farther, the exact sign and |d| <= |distance| <= (1 + relative_tolerance)
  /// |d|, with the gradient and closest point of the surface point found (see
  /// MeshDistanceField). The sign of such a far point of a closed mesh comes from the first
  /// triangle a ray from it meets (inside when the ray leaves through it); an open mesh, whose
  /// sign is the side of the nearest surface, gets the exact query. Exact for primitives.
  SignedDistanceResult SignedDistance(const Eigen::Vector3d& p_OQ, double exact_below,
                                      double relative_tolerance) const;

  /// @brief SignedDistance(p_OQ) where it is below `bound` (any finite value; inside points
  /// have d < 0): true and *out set to exactly SignedDistance(p_OQ) when d < bound; false when
  /// d >= bound (*out untouched). Far cheaper than the full query for a point whose |d| is well
  /// above |bound|: the search stops at |bound|, and the side of such a point of a closed mesh is
  /// settled with a ray.
  bool SignedDistanceBelow(const Eigen::Vector3d& p_OQ, double bound,
                           SignedDistanceResult* out) const;

  /// The analytic primitive when built from one.
  const std::optional<Primitive>& analytic() const;

  /// The mesh ray caster (also for primitive-backed objects: rays on the tessellation).
  const MeshRayCaster& ray_caster() const;
  /// The mesh distance field (also for primitive-backed objects: the tessellation).
  const MeshDistanceField& distance_field() const;

  struct Impl;

 private:
  friend ObjectModel internal::ObjectFromAnalysedMesh(TriangleMesh, std::string, MeshLoadReport,
                                                      std::unique_ptr<internal::MeshIndex>);
  explicit ObjectModel(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

/// @brief Loads an object: a primitive spec (`box:...`, see ParsePrimitiveSpec), a procedural
/// name (`cup`, `flask`, see procedural.h), or a mesh file (LoadMesh). A bare name of a bundled
/// YCB scan (e.g. `013_apple` or `apple`) that is not an existing file resolves to
/// meshes/data/ycb/<name>.obj. `options.scale` applies to mesh files only.
/// @throws std::invalid_argument naming the object on any error, including a non-zero scale
///   with a primitive spec or procedural name.
ObjectModel LoadObject(const std::string& path_or_spec, const MeshLoadOptions& options = {});

/// Folder of the bundled YCB scans: meshes/data/ycb of the data folder (meshes/data_directory.h).
/// @throws std::invalid_argument when the data folder is not found.
std::string BundledYcbFolder();

}  // namespace trigrasp::meshes
