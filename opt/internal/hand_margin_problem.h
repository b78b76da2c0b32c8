#pragma once
// The hand-level margin NLP of the Ipopt stage: z = (ξ, q), ξ ∈ R^6 a wrist twist about the warm
// start X_OH0 (translation, rotation vector; see kinematics::ApplyWristTwist) and q the hand's
// independent joint variables (couplings hold by construction, limits are bounds).
//
// Contacts are the contact pads themselves: p_i = pad_i(ξ, q), n_i = −∇sd(p_i) (the object's
// inward surface normal at the pad's nearest surface point). Side constraints g(z):
//   reach      sd(p_i) = 0                              (pad on the surface), one per pad;
//   facing     nhat_pad_i · n_i ≥ cos(max_pad_angle)    (the pad pushes, not its edge);
//   collision  sd(link) ≥ −penetration_allowance        every link with a hull;
//   table      height(link) ≥ 0 above z_table           with a table;
//   self       dist(link_a, link_b) ≥ 0                 every link pair the checker watches.
// Derivatives: pad Jacobians from kinematics (analytic), the rotation-vector chain through the
// SO(3) left Jacobian, distance gradients from kinematics (witness point fixed); the curvature
// term dn/dp = −∇²sd(p) by central differences of the object's signed-distance gradient.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_collision.h"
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
  bool self_collision = true;               ///< Add the finger-vs-finger rows.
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
  std::vector<int> link_row_;               // link index -> position in hull_links_ or -1
  std::vector<std::pair<int, int>> pairs_;  // self-collision pairs
  double self_cutoff_m_ = 0.01;
  kinematics::HandData data_;
  kinematics::SelfCollisionChecker self_;
  std::vector<kinematics::LinkDistance> distances_;
  kinematics::PadInObject pad_;
};

/// SO(3) left Jacobian J_l(φ): d(Exp(φ) R0)/dφ_i = [J_l(φ) e_i]× Exp(φ) R0.
Eigen::Matrix3d So3LeftJacobian(const Eigen::Vector3d& phi);

}  // namespace trigrasp::opt::internal
