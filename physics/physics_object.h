#pragma once
// The object as the physics replay sees it: collision shapes (primitive geoms or convex pieces)
// and rigid-body inertia, all in the object frame O.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "meshes/object_model.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::physics {

/// One collision shape of the object, in the object frame O.
struct ObjectShape {
  /// Sphere, box and cylinder become MuJoCo primitive geoms (exact); kConvex becomes a mesh geom
  /// given only by its vertices, which MuJoCo turns into their convex hull.
  enum class Kind { kSphere, kBox, kCylinder, kConvex };
  Kind kind = Kind::kConvex;
  /// Pose of the shape frame S in O (primitives: centre, axis = local z). Identity for kConvex.
  Eigen::Isometry3d X_OS = Eigen::Isometry3d::Identity();
  /// kSphere: (radius, -, -); kBox: full edge lengths; kCylinder: (radius, height, -). Metres.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// kConvex: vertices in O (3 x V, V >= 4, not coplanar).
  Eigen::Matrix3Xd vertices;
};

/// Collision geometry and inertia of the object. Inertia is per unit mass so that the replay can
/// set any mass (ValidationOptions::object_mass).
struct PhysicsObject {
  std::string source;               ///< Object source (path or spec), for messages.
  std::vector<ObjectShape> shapes;  ///< At least one.
  /// Where the collision shapes came from: "primitive", "convex_pieces:<file>" (V-HACD pieces),
  /// "shell_hulls" (convex hull of each connected shell of the mesh).
  std::string collision_source;
  Eigen::Vector3d com_O = Eigen::Vector3d::Zero();  ///< Centre of mass in O [m].
  /// Inertia about com_O, axes of O, per kilogram [m^2]; symmetric positive definite.
  Eigen::Matrix3d inertia_per_kg = Eigen::Matrix3d::Identity() * 1e-4;
  /// How the inertia was obtained: "mesh_volume" (closed mesh or primitive, uniform density),
  /// "convex_pieces_volume" (sum of the pieces' solids), "bounding_box" (fallback for open scans).
  std::string inertia_source;
};

/// @brief Physics description of a loaded object.
///
/// Collision: an analytic sphere / box / cylinder becomes that primitive geom; a cone becomes
/// the convex hull of its tessellation. A mesh uses, when it exists, the V-HACD decomposition
/// `<convex_dir>/<stem>.obj` (`o convex_N` groups, one convex geom per group), where the stem is
/// the object's file name without extension and `convex_dir` is tried as (1) the folder
/// `ycb_convex` next to the mesh's folder, (2) the bundled meshes/data/ycb_convex. Otherwise each
/// connected shell of the mesh (triangles sharing vertex indices) becomes one convex hull (the
/// cup: body and handle).
///
/// Inertia: uniform density; from the closed mesh's volume integrals when ObjectModel::solid(),
/// else from the convex pieces' volumes, else a solid box of the mesh bounds about center().
/// @throws std::invalid_argument naming the file when a convex-piece file is unreadable or a piece
///   is degenerate.
PhysicsObject MakePhysicsObject(const meshes::ObjectModel& object);

/// Loads `source` with meshes::LoadObject and calls MakePhysicsObject.
/// @throws std::invalid_argument naming the source.
PhysicsObject LoadPhysicsObject(const std::string& source);

/// @brief Reads a V-HACD OBJ of convex pieces: one mesh per `o`/`g` group, holding the vertices
/// its faces use (re-indexed from 0) and its triangles (polygons fan-triangulated). OBJ indices
/// are global and 1-based; negative (relative) indices are accepted.
/// @throws std::invalid_argument naming the file (unreadable, bad index, no groups, a group with
///   fewer than 4 vertices or no faces).
std::vector<meshes::TriangleMesh> ReadConvexPieces(const std::string& path);

}  // namespace trigrasp::physics
