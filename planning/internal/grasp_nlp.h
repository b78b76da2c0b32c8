#pragma once
// The optimiser's Ipopt NLP over one preform (design.md, "The Ipopt NLP"): parameters
// z = (θ, ξ, q) — the preform parameters, a wrist twist about the warm start X_OH0 (translation,
// rotation vector; kinematics::ApplyWristTwist, chained through the SO(3) left Jacobian) and the
// hand's independent joints — as an opt::MarginProblem, so the ray-shooting margin (gauge form,
// opt/margin_nlp.h) is the objective. The contacts are the preform's ray-cast contacts at θ
// (what both planners report), with exact first derivatives (contact_jacobians.h). Side rows,
// each a smooth function with its exact first derivative:
//   reach      touch_i(ξ, q) − p_i(θ) = 0 (3 rows per contact), touch_i the point of the pad's
//              link where acceptance measures the reach (LinkTouchPoint at the active-set
//              configuration), held fixed on the link;
//   touch      max_v n_i(θ) · (v − touch_i) ≤ β over the hull vertices v and the pad point of
//              that link (the link's support along n_i): touch_i stays within the band
//              LinkTouchPoint counts as touching (β = half of kTouchBand), so acceptance measures
//              the reach there; one row per contact, its derivative that of the argmax point;
//   collision  sd(X_OL s) ≥ −δ for link-hull samples s near the object, and for object mesh
//              vertices v near a hull max_f (n_f · X_OL⁻¹ v + d_f) ≥ −δ (the two directions of
//              kinematics::HandObjectDistances, which acceptance uses);
//   self       the FCL (GJK/EPA) distance of each finger–finger / finger–palm hull pair of the
//              checker near contact ≥ −δ_self (its bounding-sphere gap while that exceeds the
//              checker's cutoff);
//   table      per link near the table, its lowest hull vertex above z_table − δ_table.
// Joint limits, preform bounds and a box around X_OH0 are bounds. Which samples, vertices, link
// pairs, table links and touch points are rows is an active set, chosen at a configuration
// (SetActiveSet) and extended between solves; a solution therefore passes acceptance only when the
// points not in the set stay clear, which the caller checks with CheckAcceptance.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_collision.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "opt/margin_nlp.h"
#include "planning/acceptance.h"
#include "planning/internal/contact_jacobians.h"
#include "planning/plan_result.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning::internal {

/// Settings of GraspNlp.
struct GraspNlpSettings {
  double penetration_allowance_m = 5e-4;  ///< δ of the collision rows.
  double self_allowance_m = 0;            ///< δ_self of the self-collision rows.
  double table_allowance_m = 5e-4;        ///< δ_table of the table rows.
  /// Hull samples and object vertices within this of the object / of a hull, link pairs and
  /// links within this of each other / of the table become rows [m].
  double activation_distance_m = 4e-3;
  int max_sample_rows_per_link = 3;  ///< Nearest samples per link kept as rows (per activation).
  int max_vertex_rows_per_link = 3;  ///< Deepest object vertices per link kept as rows.
  double wrist_translation_bound_m = 0.05;  ///< |ξ_t| per axis around X_OH0.
  double wrist_rotation_bound_rad = 0.6;    ///< |ξ_r| per axis around X_OH0.
  bool table = false;                       ///< Table rows (the object rests on z = z_table).
  double z_table = 0;
};

/// One configuration of the NLP's world: preform parameters, wrist pose and joints.
struct GraspConfiguration {
  taxonomy::PreformVector theta;
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;
};

/// The NLP of one preform from one warm start (see the file comment).
class GraspNlp : public opt::MarginProblem {
 public:
  /// @param self finger–finger / finger–palm pairs (may be null: no self rows); must outlive
  ///   this problem, as must the object, hand and preform.
  GraspNlp(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
           const taxonomy::Preform& preform, const kinematics::SelfCollisionChecker* self,
           const GraspNlpSettings& settings);

  /// Sets the warm start X_OH0 = start.X_OH (ξ = 0) and rebuilds the active set at `start`.
  /// Returns false when the preform's rays miss at start.theta.
  bool SetStart(const GraspConfiguration& start);
  /// Adds to the active set what is near the object (or the other link) at z, and moves each
  /// contact's touch point to where acceptance measures it at z. Returns the number of rows
  /// added or moved. The row count changes: a new solve must follow.
  int ExtendActiveSet(const Eigen::VectorXd& z);

  /// z of a configuration (its X_OH near X_OH0).
  Eigen::VectorXd Params(const GraspConfiguration& c) const;
  /// Configuration of z (θ clamped to the preform bounds, q to the joint limits).
  GraspConfiguration Configuration(const Eigen::VectorXd& z) const;
  /// The grasp at z: type, preform, pose, joints, the ray-cast contacts at θ (pads of the
  /// preform). Quality and acceptance measures are left to the caller. False when a ray misses.
  bool GraspAt(const Eigen::VectorXd& z, PlannedGrasp* grasp);

  /// Called once per Evaluate (each is one quality evaluation of a contact set).
  void set_on_evaluate(std::function<void()> f) { on_evaluate_ = std::move(f); }

  // opt::MarginProblem
  int num_params() const override { return np_ + 6 + nd_; }
  int num_contacts() const override { return preform_.num_contacts(); }
  int num_constraints() const override;
  void GetBounds(Eigen::VectorXd* z_lower, Eigen::VectorXd* z_upper) const override;
  void GetConstraintBounds(Eigen::VectorXd* g_lower, Eigen::VectorXd* g_upper) const override;
  bool Evaluate(const Eigen::VectorXd& z, std::vector<opt::ContactJet>* contacts,
                Eigen::VectorXd* g, Eigen::MatrixXd* dg_dz) override;

  /// Row ranges and active-set sizes, for tests and diagnostics.
  int reach_row() const { return 0; }
  int touch_row() const { return 3 * num_contacts(); }
  int num_touch_rows() const { return num_contacts(); }
  int collision_row() const { return touch_row() + num_touch_rows(); }
  int num_sample_rows() const { return static_cast<int>(samples_.size()); }
  int num_vertex_rows() const { return static_cast<int>(vertices_.size()); }
  int self_row() const { return collision_row() + num_sample_rows() + num_vertex_rows(); }
  int num_self_rows() const { return static_cast<int>(self_pairs_.size()); }
  int table_row() const { return self_row() + num_self_rows(); }
  int num_table_rows() const { return static_cast<int>(table_links_.size()); }

 private:
  struct LinkPoint {  // a point fixed on a link
    int link = -1;
    Eigen::Vector3d p_L = Eigen::Vector3d::Zero();
  };
  struct VertexRow {  // an object vertex against a link's hull
    int link = -1;
    int vertex = -1;
    Eigen::Vector3d p_O = Eigen::Vector3d::Zero();
  };
  // d p_O / d z columns of a point fixed on `link` at p_O (object frame), into row block J
  // (3 x num_params) for the wrist and joint columns (θ columns untouched).
  void PointJacobianZ(int link, const Eigen::Vector3d& p_O,
                      Eigen::Matrix<double, 3, Eigen::Dynamic>* J);
  // FK and the wrist pose at z; false when z is not finite.
  bool Pose(const Eigen::VectorXd& z);
  void AddNear(bool touch_points);

  const meshes::ObjectModel& object_;
  const kinematics::HandModel& hand_;
  const taxonomy::Preform& preform_;
  const kinematics::SelfCollisionChecker* self_;
  GraspNlpSettings settings_;
  int np_ = 0, nd_ = 0;
  std::vector<int> hull_links_;
  Eigen::Isometry3d X_OH0_ = Eigen::Isometry3d::Identity();
  // Active set.
  std::vector<LinkPoint> touch_;  // per contact
  std::vector<LinkPoint> samples_;
  std::vector<VertexRow> vertices_;
  std::vector<std::pair<int, int>> self_pairs_;  // in the checker's pair order
  std::vector<int> table_links_;
  // Scratch of the current evaluation.
  kinematics::HandData data_;
  Eigen::Isometry3d X_OH_ = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d Jl_ = Eigen::Matrix3d::Identity();
  taxonomy::PreformContacts contacts_;
  PreformContactJacobians jac_;
  kinematics::DofJacobian J_point_;
  std::vector<kinematics::LinkDistance> self_distances_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_tmp_;
  std::function<void()> on_evaluate_;
};

}  // namespace trigrasp::planning::internal
