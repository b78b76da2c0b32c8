#pragma once
// Collision geometry of the hand: link convex hulls against an object (signed distance of the
// object evaluated on hull sample points, and object vertices inside the hulls), against a table
// plane, and finger against finger (hull-hull signed distance). Distances come with witness points
// and gradients w.r.t. q and the wrist twist (the parametrisation of ApplyWristTwist in
// forward_kinematics.h).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"

namespace trigrasp::meshes {
class ObjectModel;
class MeshDistanceField;
}  // namespace trigrasp::meshes

namespace trigrasp::kinematics {

/// Row gradient of a scalar w.r.t. q (1 x num_dofs); never allocates.
using DofGradient = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxDofs>;

/// Smallest signed distance between one hand link and something else (object, table or another
/// link). Negative = penetration depth (as far as the samples / hull resolve it).
struct LinkDistance {
  int link = -1;        ///< Hand link index.
  int other_link = -1;  ///< Second hand link (self-collision pairs), else -1.
  double distance = 0;  ///< Signed distance [m].
  /// Witness point on the link (object frame for object/table queries, hand frame H for
  /// self-collision pairs), and the same point in the link frame L.
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_other = Eigen::Vector3d::Zero();    ///< Witness on the object/table/other link.
  Eigen::Vector3d p_other_L = Eigen::Vector3d::Zero();  ///< Other link's witness in its frame.
  /// Unit direction in which moving p_link increases the distance (same frame as p_link).
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
};

/// Options for the hand-object query.
struct HandObjectOptions {
  /// Distances above this are not refined [m]: a link whose bounding sphere (or every sample
  /// group, see LinkHull) is bounded farther than cutoff_m is reported with that lower bound
  /// (> cutoff_m) instead of its exact sample minimum. Below cutoff_m results are exact minima
  /// over the samples.
  double cutoff_m = 0.05;
  /// Sample distances whose magnitude is below (1 + relative_tolerance) max(exact_band_m,
  /// |cutoff_m|) are exact; beyond that band (and for the bounding spheres of links and sample
  /// groups, always) the object is searched only to relative_tolerance, and the value used is the
  /// lower bound that gives (an inside value is kept: it can only overstate the depth, by at most
  /// that fraction). A link within the cutoff therefore still gets its exact minimum unless a
  /// sample is deeper than the band. An exact far query on a fine mesh visits every patch nearly
  /// as near as the nearest point, so its cost grows with the mesh resolution; this one does not.
  double exact_band_m = 0.002;
  double relative_tolerance = 0.05;  ///< see exact_band_m.
  bool include_palm = true;          ///< Also check the root link.
};

/// Signed distance of every link (with a hull) to the object: the minimum over the hull's sample
/// points (LinkHull::samples) of the object's signed distance, and, when the hull's bounding sphere
/// reaches the object, minus the depth of the object's deepest mesh vertex inside the hull (its
/// distance to the nearest hull facet; the witness is then that vertex and that facet, direction
/// minus the facet normal). The second part catches thin features, e.g. a bowl's rim, that enter
/// the hull between samples. One entry per link with a hull,
/// in link order, appended to *out after clearing it (no allocation once out has the capacity).
/// Data must hold FK for the current q; X_OH places the hand in the object frame.
void HandObjectDistances(const HandModel& model, const HandData& data,
                         const Eigen::Isometry3d& X_OH, const meshes::ObjectModel& object,
                         const HandObjectOptions& options, std::vector<LinkDistance>* out);
/// Lower bounds of one link's sample-group distances (LinkHull groups), kept between queries of a
/// link that moves in small steps (conservative advancement). Signed distance is 1-Lipschitz, so
/// after a motion that carries no point of the link farther than m, every bound less m is still
/// a lower bound: only the groups that may then come within the cutoff are queried again.
struct GroupBounds {
  std::vector<double> bound;  ///< Per group (empty: none taken yet) [m].
  /// Subtracts `moved_m` (an upper bound on how far any point of the link moved since the last
  /// query) from every bound.
  void Moved(double moved_m);
};

/// The same measure for one link only (it must have a hull). With `bounds` (for that link, may
/// be null), its group bounds are reused and refreshed: the distance below the cutoff is the same
/// sample minimum, and above it a (possibly lower) lower bound.
/// @throws std::invalid_argument for a link without a hull or out of range.
LinkDistance LinkObjectDistance(const HandModel& model, const HandData& data,
                                const Eigen::Isometry3d& X_OH, const meshes::ObjectModel& object,
                                int link, const HandObjectOptions& options,
                                GroupBounds* bounds = nullptr);
/// Same against a bare MeshDistanceField (object-frame mesh).
void HandObjectDistances(const HandModel& model, const HandData& data,
                         const Eigen::Isometry3d& X_OH, const meshes::MeshDistanceField& object,
                         const HandObjectOptions& options, std::vector<LinkDistance>* out);

/// Height of every link's hull above the table plane z = z_table (object frame): exact for the
/// hull (minimum over its vertices). One entry per link with a hull.
void HandTableDistances(const HandModel& model, const HandData& data, const Eigen::Isometry3d& X_OH,
                        double z_table, std::vector<LinkDistance>* out);

/// Finger self-collision: signed distance between the hulls of every pair of links of different
/// fingers (and each finger's links against the palm unless `include_palm` is false), witness
/// points in the hand frame H. Pairs whose bounding spheres are farther apart than cutoff_m are
/// skipped. Convex-convex distance via FCL (GJK/EPA), hidden behind this interface.
class SelfCollisionChecker {
 public:
  explicit SelfCollisionChecker(const HandModel& model, bool include_palm = false,
                                double cutoff_m = 0.01);
  ~SelfCollisionChecker();
  SelfCollisionChecker(SelfCollisionChecker&&) noexcept;
  SelfCollisionChecker& operator=(SelfCollisionChecker&&) noexcept;

  /// Appends one LinkDistance per close pair to *out (cleared first).
  void Distances(const HandData& data, std::vector<LinkDistance>* out) const;
  /// Like Distances, for the pairs that include a link with links[l] != 0 only, and every such
  /// pair reported: one whose bounding spheres are farther apart than cutoff_m carries that sphere
  /// gap (a lower bound of its distance, > cutoff_m) instead of the exact distance, with witness
  /// points on the spheres. For motions that need a bound on every pair (conservative advancement).
  void BoundedDistances(const HandData& data, const std::vector<char>& links,
                        std::vector<LinkDistance>* out) const;
  /// Link pairs checked (before the sphere cutoff).
  const std::vector<std::pair<int, int>>& pairs() const;
  /// Pairs whose bounding spheres are farther apart than this are not reported [m].
  double cutoff_m() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Gradient of a LinkDistance from HandObjectDistances / HandTableDistances w.r.t. q and the
/// wrist twist xi, with the witness point held fixed on the link and the object side fixed
/// (the usual first-order distance derivative: direction . d p_link).
void ObjectDistanceGradient(const HandModel& model, const HandData& data,
                            const Eigen::Isometry3d& X_OH, const LinkDistance& d, DofGradient* d_dq,
                            Eigen::Matrix<double, 1, 6>* d_dxi);

/// Gradient of a self-collision LinkDistance w.r.t. q (wrist-independent):
/// direction . (J_link(p_link) - J_other(p_other)).
void SelfDistanceGradient(const HandModel& model, const HandData& data, const LinkDistance& d,
                          DofGradient* d_dq);

}  // namespace trigrasp::kinematics
