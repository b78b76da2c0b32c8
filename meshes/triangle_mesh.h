#pragma once
// Triangle meshes: the value type, loading from OBJ/STL/PLY, and topology checks.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace trigrasp::meshes {

/// An indexed triangle mesh in the object frame O (metres). Triangles are counter-clockwise
/// seen from outside (outward normals) for well-formed input; indices are 0-based.
struct TriangleMesh {
  Eigen::Matrix3Xd vertices;   ///< 3 x V vertex positions p_OV.
  Eigen::Matrix3Xi triangles;  ///< 3 x T vertex indices.

  int num_vertices() const { return static_cast<int>(vertices.cols()); }
  int num_triangles() const { return static_cast<int>(triangles.cols()); }
};

/// Options for LoadMesh().
struct MeshLoadOptions {
  /// Multiplies every coordinate by this factor (e.g. 0.001 for a file in millimetres).
  /// 0 = no override: the file is taken as metres and the unit check is active (the bounding box
  /// diagonal must not exceed kMaxDiagonal and its largest extent must reach kMinExtent).
  /// Any other value must be finite and > 0; a given scale disables the unit check.
  double scale = 0;
};

/// Largest bounding-box diagonal accepted without an explicit scale (metres).
inline constexpr double kMaxDiagonal = 2.0;
/// Smallest largest-extent of the bounding box accepted without an explicit scale (metres).
inline constexpr double kMinExtent = 0.005;

/// What the loader (or AnalyzeMesh) found. Defects here are warnings, not errors.
struct MeshLoadReport {
  int degenerate_dropped = 0;  ///< triangles dropped: repeated index or (near) zero area.
  bool watertight = false;     ///< closed, no self-intersecting pairs, and the check complete.
  bool closed = false;         ///< every edge (by vertex index) used exactly twice, oppositely.
  int boundary_edges = 0;      ///< edges used by exactly one triangle.
  int non_manifold_edges = 0;  ///< edges used by three or more triangles.
  int inconsistent_edges = 0;  ///< edges used twice in the same direction (flipped triangles).
  int self_intersections = 0;  ///< triangle pairs sharing no vertex index that cross.
  /// False when the self-intersection check stopped at its work budget (200 box-tree pair tests
  /// per triangle + 1e6; only meshes with thousands of mutually overlapping triangles reach it):
  /// self_intersections is then a lower bound and the warning says "at least N".
  bool self_intersections_complete = true;
  int shells = 0;                     ///< connected components (triangles sharing a vertex index).
  std::vector<std::string> warnings;  ///< one human-readable line per defect found.
};

/// @brief Loads a triangle mesh from an OBJ, STL (ASCII or binary) or PLY file.
///
/// Vertex indexing of the file is kept (no welding by position): OBJ is read by an own reader
/// (assimp 5.2 would duplicate every face corner), PLY through assimp. STL stores no indexing;
/// its corners are joined only where their coordinates are bit-identical, which is the only
/// indexing the format implies. Binary STL is recognised by its size (84 + 50 n bytes) even when
/// its header starts with "solid". Polygons are fan-triangulated. Degenerate triangles are dropped
/// and counted; unused vertices are kept.
/// @param[in] path   mesh file; the format is taken from the extension (.obj, .stl, .ply; any
/// case).
/// @param[in] options scale / unit check, see MeshLoadOptions.
/// @param[out] report if not null, receives the topology analysis (AnalyzeMesh) of the file's
///   triangles before degenerate ones are dropped (a zero-area triangle encloses nothing, so a
///   surface closed with it counts as closed), plus `degenerate_dropped`.
/// @throws std::invalid_argument naming the file: missing or unreadable file, unsupported format,
///   parse error, zero (non-degenerate) triangles, NaN/inf coordinates, an index out of range,
///   a bad `scale`, or a size that fails the unit check.
TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options = {},
                      MeshLoadReport* report = nullptr);

/// @brief Every vertex of a mesh file as stored (3 x V, file units, no unit check), for geometry
/// whose triangles are not needed (a hand link's convex collision hull).
///
/// A binary STL (recognised by its size, 84 + 50 n bytes with n > 0, whatever its header says)
/// gives its facet corners, three per facet in file order; any other file goes through assimp
/// (COLLADA, OBJ, PLY, ASCII STL, ...) with every node transform applied.
/// @throws std::invalid_argument naming the file when it cannot be read or parsed, has no vertex,
///   or has a non-finite coordinate.
Eigen::Matrix3Xd LoadMeshVertices(const std::string& path);

/// @brief Topology and defect analysis: boundary / non-manifold / inconsistent edges, shells and
/// self-intersections (BVH over triangle boxes, exact segment-triangle crossing tests; triangles
/// sharing a vertex index are never counted, nor pairs that only touch). O(T log T) typically.
/// `degenerate_dropped` is left 0.
MeshLoadReport AnalyzeMesh(const TriangleMesh& mesh);

/// @brief Drops triangles with a repeated index or with |e1 x e2| <= 1e-12 * (longest edge)^2
/// (i.e. numerically zero area); returns how many were dropped.
int DropDegenerateTriangles(TriangleMesh* mesh);

/// @brief Throws std::invalid_argument (message starts with `what`) when the mesh has no
/// triangles, a non-finite coordinate or an index out of range.
void ValidateMesh(const TriangleMesh& mesh, const std::string& what);

/// Mass properties of a mesh, as a solid when closed, else as a surface.
struct MeshMassProperties {
  double volume = 0;  ///< signed enclosed volume (divergence theorem), m^3.
  double area = 0;    ///< total surface area, m^2.
  Eigen::Vector3d volume_centroid = Eigen::Vector3d::Zero();   ///< NaN-free only if volume != 0.
  Eigen::Vector3d surface_centroid = Eigen::Vector3d::Zero();  ///< area-weighted.
  /// Second moment (inertia tensor per unit density) about `volume_centroid` for a solid, or the
  /// area-weighted surface second moment about `surface_centroid` otherwise.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// @brief Volume, area, centroids and inertia (Mirtich / Eberly's polyhedral integrals).
/// @param[in] solid true to compute the volume inertia, false for the surface second moment.
MeshMassProperties ComputeMassProperties(const TriangleMesh& mesh, bool solid);

/// Axis-aligned bounds of the vertices (empty box for an empty mesh).
Eigen::AlignedBox3d MeshBounds(const TriangleMesh& mesh);

/// Appends `b` to `a` (indices of `b` shifted).
void AppendMesh(const TriangleMesh& b, TriangleMesh* a);

/// Returns a copy transformed by X_AB (vertices p_A = X_AB p_B).
TriangleMesh TransformMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X_AB);

}  // namespace trigrasp::meshes
