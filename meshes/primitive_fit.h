#pragma once
// Automatic virtual-primitive fitting: the enclosing box, sphere, cylinder and cone/frustum of any
// mesh, each scored, and the chosen class.

#include <string>
#include <vector>

#include "meshes/primitives.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {

class ObjectModel;

/// One enclosing primitive of one class, with its score terms.
///
/// Definitions (H = convex hull of the mesh vertices, see FitOptions::hull_points for large ones,
/// V_H its volume; P = the candidate):
/// - volume_ratio = V_H / V_P in (0, 1]: 1 when P is exactly the hull.
/// - rms_distance: RMS over area-uniform samples of P's surface of the distance to the surface of
///   H (metres): how far a finger starting on the virtual primitive travels to the object.
/// - fit_score = volume_ratio * exp(-rms_distance / rho_P), rho_P = Circumradius(P): in (0, 1],
///   1 for a perfect fit; dimensionless, invariant to scale and pose.
struct FitCandidate {
  Primitive primitive;   ///< enclosing primitive in the object frame (axis = local z).
  double fit_score = 0;  ///< see above, in [0, 1].
  double volume_ratio = 0;
  double rms_distance = 0;
};

/// All candidates (one per class: box, sphere, cylinder, cone) and the chosen one.
struct FitResult {
  Primitive best;                        ///< the chosen candidate's primitive.
  double fit_score = 0;                  ///< the chosen candidate's score.
  std::vector<FitCandidate> candidates;  ///< box, sphere, cylinder, cone (this order).
  int best_index = 0;                    ///< index of the chosen candidate in `candidates`.
};

/// Options of FitPrimitive().
struct FitOptions {
  /// Parsimony: the chosen class is the simplest admissible one (sphere < cylinder < box < cone)
  /// whose fit_score is within this margin of the best score, so a cylinder is not reported as a
  /// cone with equal radii, nor a ball as a cube-like box. When no admissible class is that close
  /// (the best fit is a frustum that does not taper, e.g. a near-cylindrical cup), the same rule
  /// applies relative to the best admissible score.
  double parsimony_margin = 0.03;
  /// A frustum is admissible only when it tapers: (bottom_radius - top_radius) / bottom_radius >=
  /// this (a can with rims fits a frustum marginally better than a cylinder but is a cylinder).
  double min_cone_taper = 0.2;
  /// Surface samples per candidate for rms_distance.
  int surface_samples = 1500;
  /// The searches over candidate axes and rotations use at most this many hull vertices (every
  /// k-th one of a larger hull); the primitives they find are then fitted to every hull vertex,
  /// so each candidate still encloses the whole mesh. Hulls with at most this many vertices are
  /// searched on all of them.
  int search_points = 20000;
  /// H is the exact hull when at most this many vertices can be on it (vertices strictly inside
  /// the polytope of the extreme vertices in 26 directions cannot, and are dropped first). With
  /// more, H is the hull of every k-th of them and those extremes: it lies inside the true hull
  /// and, on a finely sampled surface, close to it (volume_ratio and rms_distance move by a
  /// little), while the candidates are still fitted to every vertex and enclose the mesh. The
  /// exact hull of a million points on a smooth convex scan costs seconds.
  int hull_points = 20000;
};

/// @brief Fits enclosing primitives to the mesh vertices (all of them are inside or on every
/// candidate, up to 1e-9 relative).
///
/// - box: near minimum volume: the best of the coordinate frame, the principal axes and hull-face
///   normals (each with the 2-D minimum-area rectangle of the projection, rotating calipers),
///   then a local rotation search. Frame: x shortest, z longest edge.
/// - sphere: exact minimum enclosing sphere (Welzl).
/// - cylinder: axis search over the principal axes, box axes, coordinate axes and hull-face
///   normals with the exact minimum enclosing circle of the projection, then local refinement of
///   the axis; minimum volume pi r^2 h.
/// - cone/frustum: on the cylinder's and principal axes, the minimum-volume frustum whose profile
///   r(z) = a + b z is a supporting line of the (z, r) point set (exact for the given axis).
/// @throws std::invalid_argument when the mesh is invalid or its hull has no volume (flat).
FitResult FitPrimitive(const TriangleMesh& mesh, const FitOptions& options = {});

/// Same on an object's mesh; for a primitive-backed object, the analytic primitive itself
/// (score 1 for its class; the other classes fitted to the tessellation).
FitResult FitPrimitive(const ObjectModel& object, const FitOptions& options = {});

/// @brief Score terms of an arbitrary primitive against a mesh (FitCandidate definitions).
FitCandidate ScorePrimitive(const TriangleMesh& mesh, const Primitive& primitive,
                            const FitOptions& options = {});

}  // namespace trigrasp::meshes
