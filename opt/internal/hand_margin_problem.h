#pragma once
// The hand-level margin NLP of the Ipopt stage: z = (ξ, q), ξ ∈ R^6 a wrist twist about the warm
// start X_OH0 (translation, rotation vector; see kinematics::ApplyWristTwist) and q the hand's
// independent joint variables (couplings hold by construction, limits are bounds).
//
// Contacts are the contact pads themselves: p_i = pad_i(ξ, q), n_i = −∇sd(p_i) (the object's
// inward surface normal at the pad's nearest surface point). Side constraints g(z):
//   reach      sd(p_i) = 0                              (pad on the surface), one per pad;
//   facing     nhat_pad_i · n_i ≥ cos(max_pad_angle)    (the pad pushes, not its edge);
//   collision  min_s sd(s) ≥ −penetration_allowance      every link with a hull, s over a
//              farthest-point subsample of the hull's sample points (links whose bounding sphere
//              is clear of the object by more than collision_cutoff_m use the sphere bound);
//   table      min_v z(v) − z_table ≥ 0                 with a table, v over the hull vertices.
// Derivatives: pad and point Jacobians from kinematics (analytic), the rotation-vector chain
// through the SO(3) left Jacobian, distance rows with the witness point held fixed (the usual
// first-order distance derivative); the curvature term dn/dp = −∇²sd(p) by central differences
// of the object's signed-distance gradient.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "opt/margin_nlp.h"

namespace trigrasp::opt::internal {

/// Settings of HandMarginProblem.
struct HandProblemSettings {
  double penetration_allowance_m = 0.0005;  ///< δ of the collision rows.
  double max_pad_angle_rad = 0.9;           ///< Facing rows: angle between pad and contact normals.
  bool table = false;                       ///< Add the table rows.
  double z_table = 0;                       ///< Table plane height (object frame).
  int collision_points_per_link = 48;       ///< Subsample size of each link's hull samples.
  double collision_cutoff_m = 0.01;         ///< Sphere clearance above which a link is culled.
  double wrist_translation_bound_m = 0.08;  ///< |ξ_t| bound per axis around X_OH0.
  double wrist_rotation_bound_rad = 1.2;    ///< |ξ_r| bound per axis around X_OH0.
  double curvature_step_m = 1e-5;           ///< Central-difference step of ∇²sd.
};

class HandMarginProblem : public MarginProblem {
 public:
  /// @param pads contact pads (3 or 4), in the order of the contacts.
  HandMarginProblem(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                    std::vector<kinematics::PadId> pads, const Eigen::Isometry3d& X_OH0,
                    const HandProblemSettings& settings);

  int num_params() const override { return 6 + nd_; }
  int num_contacts() const override { return static_cast<int>(pads_.size()); }
  int num_constraints() const override;
  void GetBounds(Eigen::VectorXd* z_lower, Eigen::VectorXd* z_upper) const override;
  void GetConstraintBounds(Eigen::VectorXd* g_lower, Eigen::VectorXd* g_upper) const override;
  bool Evaluate(const Eigen::VectorXd& z, std::vector<ContactJet>* contacts, Eigen::VectorXd* g,
                Eigen::MatrixXd* dg_dz) override;

  /// z of a hand configuration (X_OH near X_OH0): ξ = (t − t0, Log(R R0ᵀ)).
  Eigen::VectorXd ParamsFromPose(const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& q) const;
  /// Wrist pose and joints of z.
  Eigen::Isometry3d WristPose(const Eigen::VectorXd& z) const;
  Eigen::VectorXd Joints(const Eigen::VectorXd& z) const;

  /// Row ranges, for diagnostics and tests.
  int reach_row() const { return 0; }
  int facing_row() const { return num_contacts(); }
  int collision_row() const { return 2 * num_contacts(); }
  int num_hull_links() const { return static_cast<int>(hull_links_.size()); }

 private:
  const meshes::ObjectModel& object_;
  const kinematics::HandModel& hand_;
  std::vector<kinematics::PadId> pads_;
  Eigen::Isometry3d X_OH0_;
  HandProblemSettings settings_;
  int nd_;
  std::vector<int> hull_links_;             // links with a hull, in link order
  std::vector<Eigen::Matrix3Xd> points_L_;  // collision subsample per hull link (link frame)
  kinematics::HandData data_;
  kinematics::DofJacobian J_point_;
  kinematics::PadInObject pad_;
};

/// `count` points of `points` chosen by farthest-point sampling from the first (all if fewer).
Eigen::Matrix3Xd FarthestPointSubsample(const Eigen::Matrix3Xd& points, int count);

/// SO(3) left Jacobian J_l(φ): d(Exp(φ) R0)/dφ_i = [J_l(φ) e_i]× Exp(φ) R0.
Eigen::Matrix3d So3LeftJacobian(const Eigen::Vector3d& phi);

}  // namespace trigrasp::opt::internal
